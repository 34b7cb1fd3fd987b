//! GPU timestamps for `--stats` and the benchmark: labelled marks, read after the fence.

use super::{check, context::Shared, live::Kind, Cmd, Context};
use crate::Result;
use ash::vk;
use std::sync::Arc;

pub struct Timestamps {
    shared: Arc<Shared>,
    pool: vk::QueryPool,
    capacity: u32,
    labels: Vec<String>,
    /// The recording the pool was last reset in ([`Cmd::recording`]): marks are recorded
    /// only there, so each query is written once after its reset.
    reset_in: u64,
}

impl Timestamps {
    pub fn new(ctx: &Context, capacity: u32) -> Result<Timestamps> {
        let info = vk::QueryPoolCreateInfo::default()
            .query_type(vk::QueryType::TIMESTAMP)
            .query_count(capacity);
        // SAFETY: valid create info on a live device.
        let pool = check("vkCreateQueryPool", unsafe {
            ctx.device().create_query_pool(&info, None)
        })?;
        ctx.shared.created(Kind::QueryPool);
        ctx.name(pool, "timestamps");
        Ok(Timestamps {
            shared: ctx.shared.clone(),
            pool,
            capacity,
            labels: vec![],
            reset_in: 0,
        })
    }

    /// Resets the pool at the start of a frame's commands.
    pub fn reset(&mut self, cmd: &Cmd) {
        self.labels.clear();
        cmd.assert_outside_rendering("a query reset");
        self.reset_in = cmd.recording;
        // SAFETY: recording state, outside any rendering (asserted).
        unsafe {
            cmd.device
                .cmd_reset_query_pool(cmd.raw, self.pool, 0, self.capacity)
        };
    }

    /// The frame's marks go on in `cmd`, a recording submitted after the one that reset
    /// the pool (a frame that stopped to read what it drew so far): queue order puts the
    /// reset before every mark of `cmd`, and the labels keep counting from the reset.
    pub fn go_on_in(&mut self, cmd: &Cmd) {
        self.reset_in = cmd.recording;
    }

    /// Marks the moment all earlier commands finished; marks beyond capacity are dropped.
    pub fn mark(&mut self, cmd: &Cmd, label: impl Into<String>) {
        let index = self.labels.len() as u32;
        assert_eq!(
            self.reset_in, cmd.recording,
            "timestamps marked in a recording that did not reset them"
        );
        if index < self.capacity {
            self.labels.push(label.into());
            // SAFETY: the pool was reset in this recording (asserted) and `index` is
            // written once since (the labels count up from the reset).
            unsafe {
                cmd.device.cmd_write_timestamp2(
                    cmd.raw,
                    vk::PipelineStageFlags2::ALL_COMMANDS,
                    self.pool,
                    index,
                )
            };
        }
    }

    /// (label, nanoseconds since the previous mark) for every mark after the first.
    pub fn read(&self) -> Result<Vec<(String, f64)>> {
        let n = self.labels.len();
        if n < 2 {
            return Ok(vec![]);
        }
        let mut ticks = vec![0u64; n];
        // SAFETY: the frame's fence was waited for, so every query is available.
        check("vkGetQueryPoolResults", unsafe {
            self.shared.device.get_query_pool_results(
                self.pool,
                0,
                &mut ticks,
                vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT,
            )
        })?;
        let period = self.shared.timestamp_period_ns as f64;
        Ok((1..n)
            .map(|i| {
                (
                    self.labels[i].clone(),
                    ticks[i].saturating_sub(ticks[i - 1]) as f64 * period,
                )
            })
            .collect())
    }
}

impl Drop for Timestamps {
    fn drop(&mut self) {
        // SAFETY: no frame using the pool is pending when its owner drops it.
        unsafe { self.shared.device.destroy_query_pool(self.pool, None) };
        self.shared.destroyed(Kind::QueryPool);
    }
}
