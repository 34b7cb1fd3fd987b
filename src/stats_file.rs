//! What `senka render --stats` writes (docs/interface.md section 7.1): the file's keys in
//! order, and the frame's named values as JSON objects in frame order.

/// What `--stats` writes (docs/interface.md section 7.1), keys in this order.
#[derive(serde::Serialize)]
pub(crate) struct StatsFile<'a> {
    pub(crate) scene: String,
    pub(crate) backend: &'a str,
    pub(crate) device: &'a str,
    pub(crate) width: u32,
    pub(crate) height: u32,
    pub(crate) gpu_ms: InOrder<'a, f64>,
    pub(crate) cpu_ms: InOrder<'a, f64>,
    pub(crate) counts: InOrder<'a, u64>,
}

/// Named values written as a JSON object in their order (the frame's), a name that comes
/// again made unique by " (2)", " (3)", ...
pub(crate) struct InOrder<'a, V>(pub(crate) &'a [(String, V)]);

impl<V: serde::Serialize> serde::Serialize for InOrder<'_, V> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (name, value) in unique_names(self.0) {
            map.serialize_entry(&name, value)?;
        }
        map.end()
    }
}

/// `list`'s names, each one that came before given the first free " (K)", K from 2.
pub(crate) fn unique_names<V>(list: &[(String, V)]) -> Vec<(String, &V)> {
    let mut used = std::collections::HashSet::new();
    list.iter()
        .map(|(name, value)| {
            let mut unique = name.clone();
            let mut k = 2;
            while !used.insert(unique.clone()) {
                unique = format!("{name} ({k})");
                k += 1;
            }
            (unique, value)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn stats_lists_are_objects_in_order_with_unique_names() {
        let list: Vec<(String, u64)> = ["b", "a", "b", "b (2)", "b"]
            .iter()
            .enumerate()
            .map(|(i, n)| (n.to_string(), i as u64))
            .collect();
        assert_eq!(
            serde_json::to_string(&super::InOrder(&list)).unwrap(),
            r#"{"b":0,"a":1,"b (2)":2,"b (2) (2)":3,"b (3)":4}"#
        );
    }
}
