//! What the viewer's keys and mouse change, as plain state applied to a copy of the scene
//! each frame: the orbit camera, the selected light and its position, and the modes (shading
//! model, BRDF, shadow technique per light, debug view, transparency order). Nothing here
//! knows about the window; `mod.rs` maps events to these calls.

use glam::{Quat, Vec3};
use senka::render::{DebugView, RenderOptions};
use senka::scene::{Brdf, Camera, LightKind, Scene, Shading, ShadowTechnique, TransparencyOrder};

/// The keys, as F1 and `senka view --help` print them (and the README's table).
pub const KEYS: &[(&str, &str)] = &[
    ("left drag", "orbit the camera around its target"),
    (
        "right drag",
        "pan (move the target and the camera together)",
    ),
    ("wheel", "zoom (move toward or away from the target)"),
    ("L", "select the next light"),
    (
        "arrows, PgUp / PgDn",
        "move the selected light (x / z, y); a directional light turns",
    ),
    (
        "T",
        "the selected light's shadow: none, planar, map, pcf, pcss, volume",
    ),
    (
        "S",
        "shading model of every object: flat, Gouraud, Phong, the scene's own",
    ),
    (
        "B",
        "BRDF of every material: each model, then the scene's own",
    ),
    (
        "D",
        "debug view: off, stencil counts, normals, shadow mask (of the selected light)",
    ),
    ("O", "transparency order: sorted, exact (msaa = 1 only)"),
    ("R", "reset the camera and every mode to the scene file's"),
    ("F1", "print these keys"),
    ("Esc, Q", "quit"),
];

/// What a key does.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    Quit,
    Help,
    NextLight,
    /// The selected light moves by this many steps along x, y, z.
    MoveLight(Vec3),
    CycleShadow,
    CycleShading,
    CycleBrdf,
    CycleDebug,
    CycleTransparency,
    Reset,
}

/// The action of a key by its name: a character (`"s"`, either case) or a named key as
/// winit spells it (`"ArrowLeft"`, `"PageUp"`, `"F1"`, `"Escape"`).
pub fn action(key: &str) -> Option<Action> {
    let step = |x: f32, y: f32, z: f32| Action::MoveLight(Vec3::new(x, y, z));
    Some(match key.to_ascii_lowercase().as_str() {
        "escape" | "q" => Action::Quit,
        "f1" => Action::Help,
        "l" => Action::NextLight,
        "arrowleft" => step(-1.0, 0.0, 0.0),
        "arrowright" => step(1.0, 0.0, 0.0),
        "arrowup" => step(0.0, 0.0, -1.0),
        "arrowdown" => step(0.0, 0.0, 1.0),
        "pageup" => step(0.0, 1.0, 0.0),
        "pagedown" => step(0.0, -1.0, 0.0),
        "t" => Action::CycleShadow,
        "s" => Action::CycleShading,
        "b" => Action::CycleBrdf,
        "d" => Action::CycleDebug,
        "o" => Action::CycleTransparency,
        "r" => Action::Reset,
        _ => return None,
    })
}

/// The camera's orbit: yaw and pitch of the eye about the target, its distance.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Orbit {
    target: Vec3,
    yaw: f32,
    pitch: f32,
    distance: f32,
}

impl Orbit {
    fn of(c: &Camera) -> Orbit {
        let d = c.position - c.target;
        let distance = d.length().max(1e-3);
        Orbit {
            target: c.target,
            yaw: d.x.atan2(d.z),
            pitch: (d.y / distance).clamp(-1.0, 1.0).asin(),
            distance,
        }
    }

    fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + self.distance * Vec3::new(sy * cp, sp, cy * cp)
    }
}

/// Every interactive change, over the scene file's values.
#[derive(Clone, Debug, Default)]
pub struct Controls {
    /// `None` until the mouse moves the camera: the file's camera exactly.
    orbit: Option<Orbit>,
    pub light: usize,
    /// Offset of each light from the file's position (or direction), by index.
    light_offsets: Vec<Vec3>,
    shadows: Vec<Option<ShadowTechnique>>,
    shading: Option<Shading>,
    brdf: Option<Brdf>,
    debug: Option<DebugView>,
    transparency: Option<TransparencyOrder>,
}

fn next_of<T: Copy + PartialEq>(all: &[T], current: Option<T>) -> Option<T> {
    match current {
        None => all.first().copied(),
        Some(c) => all
            .iter()
            .position(|&x| x == c)
            .and_then(|i| all.get(i + 1))
            .copied(),
    }
}

impl Controls {
    /// Turns the orbit by a mouse drag of (dx, dy) pixels.
    pub fn rotate(&mut self, base: &Camera, dx: f32, dy: f32) {
        let o = self.orbit.get_or_insert_with(|| Orbit::of(base));
        o.yaw -= dx * 0.01;
        o.pitch = (o.pitch + dy * 0.01).clamp(-1.5, 1.5);
    }

    /// Moves target and eye together by a right drag of (dx, dy) pixels.
    pub fn pan(&mut self, base: &Camera, dx: f32, dy: f32) {
        let o = self.orbit.get_or_insert_with(|| Orbit::of(base));
        let forward = (o.target - o.eye()).normalize_or_zero();
        let right = forward.cross(base.up).normalize_or_zero();
        let up = right.cross(forward);
        let scale = o.distance * 0.002;
        o.target += (-dx * right + dy * up) * scale;
    }

    /// Wheel steps: each brings the eye 10% closer (negative: farther).
    pub fn zoom(&mut self, base: &Camera, steps: f32) {
        let o = self.orbit.get_or_insert_with(|| Orbit::of(base));
        o.distance = (o.distance * 0.9f32.powf(steps)).max(base.near * 2.0);
    }

    pub fn next_light(&mut self, scene: &Scene) {
        self.light = (self.light + 1) % scene.lights.len().max(1);
    }

    /// Moves the selected light by `step` (scene units; a directional light turns).
    pub fn move_light(&mut self, scene: &Scene, step: Vec3) {
        if scene.lights.is_empty() {
            return;
        }
        self.light_offsets.resize(scene.lights.len(), Vec3::ZERO);
        self.light_offsets[self.light] += step * (0.05 * scene.bounds().diagonal().max(1.0));
    }

    pub fn cycle_shadow(&mut self, scene: &Scene) {
        if scene.lights.is_empty() {
            return;
        }
        self.shadows.resize(scene.lights.len(), None);
        let current = self.shadows[self.light].unwrap_or(scene.lights[self.light].shadow);
        let next = next_of(ShadowTechnique::ALL, Some(current)).unwrap_or(ShadowTechnique::ALL[0]);
        self.shadows[self.light] = Some(next);
    }

    pub fn cycle_shading(&mut self) {
        self.shading = next_of(Shading::ALL, self.shading);
    }

    pub fn cycle_brdf(&mut self) {
        self.brdf = next_of(Brdf::ALL, self.brdf);
    }

    pub fn cycle_debug(&mut self) {
        self.debug = next_of(
            &[
                DebugView::Stencil,
                DebugView::Normals,
                DebugView::ShadowMask,
                DebugView::Cascades,
                DebugView::Environment,
            ],
            self.debug,
        );
    }

    pub fn cycle_transparency(&mut self, scene: &Scene) {
        let current = self.transparency.unwrap_or(scene.render.transparency_order);
        self.transparency = Some(match current {
            TransparencyOrder::Sorted if scene.render.msaa == 1 => TransparencyOrder::Exact,
            _ => TransparencyOrder::Sorted,
        });
    }

    pub fn reset(&mut self) {
        *self = Controls::default();
    }

    /// Does what a key asks, but quitting and printing the keys (the window's business).
    pub fn perform(&mut self, action: Action, base: &Scene) {
        match action {
            Action::Quit | Action::Help => {}
            Action::NextLight => self.next_light(base),
            Action::MoveLight(step) => self.move_light(base, step),
            Action::CycleShadow => self.cycle_shadow(base),
            Action::CycleShading => self.cycle_shading(),
            Action::CycleBrdf => self.cycle_brdf(),
            Action::CycleDebug => self.cycle_debug(),
            Action::CycleTransparency => self.cycle_transparency(base),
            Action::Reset => self.reset(),
        }
    }

    /// The scene as the controls show it, and the render options (the debug view).
    pub fn apply(&self, base: &Scene) -> (Scene, RenderOptions) {
        let mut s = base.clone();
        if let Some(o) = self.orbit {
            s.camera.position = o.eye();
            s.camera.target = o.target;
        }
        for (l, offset) in s.lights.iter_mut().zip(&self.light_offsets) {
            match &mut l.kind {
                LightKind::Point { position } | LightKind::Spot { position, .. } => {
                    *position += *offset
                }
                LightKind::Directional { direction } => {
                    let turn = Quat::from_rotation_y(offset.x) * Quat::from_rotation_x(offset.z);
                    *direction = (turn * *direction).normalize();
                }
            }
        }
        for (l, shadow) in s.lights.iter_mut().zip(&self.shadows) {
            if let Some(t) = shadow {
                l.shadow = *t;
            }
        }
        if let Some(shading) = self.shading {
            s.render.shading = shading;
            s.objects.iter_mut().for_each(|o| o.shading = None);
        }
        if let Some(brdf) = self.brdf {
            s.materials.iter_mut().for_each(|m| m.brdf = brdf);
        }
        if let Some(order) = self.transparency {
            s.render.transparency_order = order;
        }
        // The stencil view shows a volume light's counts: another light shows none; the
        // environment view needs an environment.
        let debug = self.debug.filter(|&d| match d {
            DebugView::Stencil => s
                .lights
                .get(self.light)
                .is_some_and(|l| l.shadow == ShadowTechnique::Volume),
            DebugView::Environment => s.environment.is_some(),
            _ => true,
        });
        let options = RenderOptions {
            debug,
            debug_light: self.light.min(s.lights.len().saturating_sub(1)),
            ..RenderOptions::default()
        };
        (s, options)
    }

    /// The modes in one line, for the title bar.
    pub fn describe(&self, scene: &Scene, options: &RenderOptions) -> String {
        let light = scene
            .lights
            .get(self.light)
            .map_or("no light".to_string(), |l| {
                format!("light {} ({}, {})", self.light, l.kind.name(), l.shadow)
            });
        let shading = self
            .shading
            .map_or("scene shading".to_string(), |s| s.to_string());
        let brdf = self
            .brdf
            .map_or("scene BRDFs".to_string(), |b| b.to_string());
        let debug = match options.debug {
            None => String::new(),
            Some(DebugView::Stencil) => " · debug: stencil".into(),
            Some(DebugView::Normals) => " · debug: normals".into(),
            Some(DebugView::ShadowMask) => " · debug: shadow mask".into(),
            Some(DebugView::Cascades) => " · debug: cascades".into(),
            Some(DebugView::Environment) => " · debug: environment".into(),
        };
        format!(
            "{light} · {shading} · {brdf} · {}{debug}",
            scene.render.transparency_order
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_orbit_starts_at_the_files_camera() {
        let c = Camera::looking_at(Vec3::new(1.0, 2.0, 6.0), Vec3::new(0.0, 0.5, 0.0));
        assert!((Orbit::of(&c).eye() - c.position).length() < 1e-5);
        let mut controls = Controls::default();
        controls.zoom(&c, 1.0);
        let o = controls.orbit.unwrap();
        assert!((o.distance - 0.9 * (c.position - c.target).length()).abs() < 1e-4);
    }

    fn two_lights() -> Scene {
        let mut s = senka::scene::parse(
            r#"
[camera]
position = [0.0, 2.0, 6.0]
target = [0.0, 0.5, 0.0]
[[light]]
kind = "point"
position = [1.0, 4.0, 1.0]
shadow = "volume"
[[light]]
kind = "directional"
direction = [0.0, -1.0, 0.0]
[[object]]
primitive = "cube"
"#,
            std::path::Path::new("test.toml"),
        )
        .expect("the test scene parses");
        s.render.msaa = 1;
        s
    }

    #[test]
    fn every_key_in_the_table_does_what_it_says() {
        let base = two_lights();
        let after = |keys: &[&str]| {
            let mut c = Controls::default();
            for k in keys {
                c.perform(action(k).unwrap_or_else(|| panic!("{k}: no action")), &base);
            }
            c.apply(&base)
        };
        let (s, _) = after(&["s"]);
        assert_eq!(s.render.shading, Shading::Flat);
        let (s, _) = after(&["B", "b"]);
        assert!(s.materials.iter().all(|m| m.brdf == Brdf::ALL[1]));
        // T cycles the selected light's technique from the file's (volume) on.
        let (s, _) = after(&["t"]);
        assert_eq!(s.lights[0].shadow, ShadowTechnique::None);
        let (s, _) = after(&["l", "t"]);
        assert_eq!(s.lights[1].shadow, ShadowTechnique::Planar);
        let LightKind::Point { position } = after(&["ArrowRight", "PageUp"]).0.lights[0].kind
        else {
            panic!("a point light")
        };
        assert!(position.x > 1.0 && position.y > 4.0 && position.z == 1.0);
        let (_, o) = after(&["d"]);
        assert_eq!((o.debug, o.debug_light), (Some(DebugView::Stencil), 0));
        let (_, o) = after(&["d", "d"]);
        assert_eq!(o.debug, Some(DebugView::Normals));
        let (s, _) = after(&["o"]);
        assert_eq!(s.render.transparency_order, TransparencyOrder::Exact);
        let (s, o) = after(&["s", "b", "t", "d", "o", "ArrowLeft", "r"]);
        assert_eq!(o, RenderOptions::default());
        assert_eq!(
            (s.render, s.lights, s.materials, s.camera),
            (
                base.render.clone(),
                base.lights.clone(),
                base.materials.clone(),
                base.camera
            )
        );
        for (k, _) in KEYS.iter().filter(|(k, _)| k.len() == 1) {
            assert!(action(k).is_some(), "{k}");
        }
        for k in ["F1", "Escape", "q", "ArrowUp", "ArrowDown", "PageDown"] {
            assert!(action(k).is_some(), "{k}");
        }
    }

    #[test]
    fn modes_cycle_through_every_value_and_back_to_the_scenes() {
        let mut c = Controls::default();
        let mut seen = vec![];
        for _ in 0..Shading::ALL.len() + 1 {
            c.cycle_shading();
            seen.push(c.shading);
        }
        assert_eq!(seen.last(), Some(&None));
        assert_eq!(seen.len(), 4);
    }
}
