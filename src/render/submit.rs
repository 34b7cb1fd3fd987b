//! One frame from scene to submission: the packet and plan built, the resources the
//! plan needs made or reused (targets, atlas, pipelines), the slot's per-frame data
//! uploaded, the plan recorded (and, in a window, the present pass) and submitted.

use super::execute;
use super::present;
use super::resources::{self, Targets, VolumeBuffers};
use super::{
    FrameTicket, InFlight, PreparedScene, Presentation, Read, Renderer, FRAMES_IN_FLIGHT,
    VULKAN_CLIP,
};
use crate::backend::RenderOptions;
use crate::plan::{Readback, Step};
use crate::scene::Scene;
use crate::vk::Image;
use crate::{Error, Result};
use std::sync::Arc;
use std::time::Instant;

impl Renderer {
    /// Records and submits one frame, into a window when `present` says where.
    pub(super) fn submit_to(
        &mut self,
        prepared: &mut PreparedScene,
        scene: &Scene,
        options: &RenderOptions,
        read: Read,
        present: Option<Presentation>,
    ) -> Result<FrameTicket> {
        let started = Instant::now();
        if !prepared.matches(scene) {
            return Err(Error::Unsupported(
                "the scene's meshes or materials changed since it was prepared: prepare it again"
                    .into(),
            ));
        }
        let index = (self.next_frame % FRAMES_IN_FLIGHT as u64) as usize;
        self.collect(index)?;
        let waited_ms = started.elapsed().as_secs_f64() * 1e3;

        let linear = read == Read::Linear;
        let mut planned = prepared.front.plan(scene, options, linear, VULKAN_CLIP);
        let size = planned.size;
        let packet = &prepared.front.packet;
        let plan = &planned.plan;
        let works = plan.works(packet);

        let t = Instant::now();
        let output = packet.output();
        if let (Some(geometry), true) = (&prepared.front.volumes, prepared.volume_buffers.is_none())
        {
            let buffers = VolumeBuffers::new(&self.ctx, geometry)?;
            prepared.volume_buffers = Some(Arc::new(buffers));
            self.counters.volume_uploads += 1;
        }
        if !prepared
            .targets
            .as_ref()
            .is_some_and(|t| t.size.holds(&size))
        {
            prepared.targets = Some(Arc::new(Targets::new(&self.ctx, &self.layouts, size)?));
            self.counters.target_builds += 1;
        }
        if let Some(desc) = packet.atlas {
            if prepared.atlas.as_ref().is_none_or(|(d, _)| *d != desc) {
                let atlas = resources::atlas(&self.ctx, desc)?;
                prepared.atlas = Some((desc, Arc::new(atlas)));
                self.counters.atlas_builds += 1;
            }
        }
        self.pipelines
            .prepare(&self.layouts.pipeline, &works, packet, &size)?;
        if let Some(p) = &present {
            if (p.swapchain.width, p.swapchain.height) != (output.width, output.height) {
                return Err(Error::Unsupported(format!(
                    "a {}x{} frame cannot be presented on a {}x{} swapchain",
                    output.width, output.height, p.swapchain.width, p.swapchain.height
                )));
            }
            self.pipelines
                .present(&self.layouts.pipeline, p.swapchain.format)?;
        }
        let pipelines_ms = t.elapsed().as_secs_f64() * 1e3;

        let t = Instant::now();
        let slot = &mut self.slots[index];
        let atlas: &Image = match (&packet.atlas, &prepared.atlas) {
            (Some(_), Some((_, a))) => a,
            _ => &self.layouts.no_atlas,
        };
        // The objects' storage buffer: read by the deferred steps and the shadow-map casters.
        let objects = plan.needs_gbuffer()
            || plan
                .steps
                .iter()
                .any(|s| matches!(s, Step::ShadowMap { .. }));
        slot.upload(
            &self.ctx,
            &self.layouts,
            packet,
            VULKAN_CLIP,
            atlas,
            objects,
        )?;
        let pixels = output.width as u64 * output.height as u64;
        let stencil = plan.steps.contains(&Step::ReadStencil);
        match read {
            Read::Encoded => slot.readback_buffer(&self.ctx, 4 * pixels, Readback::Encoded)?,
            // RGBA, 32-bit floats.
            Read::Linear => slot.readback_buffer(&self.ctx, 16 * pixels, Readback::Linear)?,
            Read::Nothing => {}
        }
        if stencil {
            slot.readback_buffer(&self.ctx, pixels, Readback::Stencil)?;
        }
        let counts_layers = plan.next_count(0).is_some();
        if counts_layers {
            slot.readback_buffer(&self.ctx, pixels, Readback::LayerCounts)?;
        }
        let upload_ms = t.elapsed().as_secs_f64() * 1e3;

        let t = Instant::now();
        let targets = match &prepared.targets {
            Some(t) => t.clone(),
            None => {
                return Err(Error::Unsupported(
                    "the frame's targets were not made".into(),
                ))
            }
        };
        let resources = execute::FrameResources {
            layout: &self.layouts.pipeline,
            frame_set: &slot.set,
            draw_set: &slot.draw_set,
            strides: slot.strides(),
            pipelines: &self.pipelines,
            scene: &prepared.buffers,
            volumes: prepared.volume_buffers.as_deref(),
            volume_indices: &slot.volume_indices,
            sorted_indices: &slot.sorted_indices,
            targets: &targets,
            size,
            atlas,
            // A window's screenshot is copied from the presented image instead.
            readback: slot
                .readback
                .as_ref()
                .filter(|_| read != Read::Nothing && present.is_none()),
            stencil_readback: slot.stencil_readback.as_ref().filter(|_| stencil),
            count_readback: slot.count_readback.as_ref().filter(|_| counts_layers),
        };
        let timestamps = &mut slot.timestamps;
        let onto = match &present {
            Some(p) => {
                let image = &p.swapchain.images[p.index as usize];
                let pipeline = self
                    .pipelines
                    .present_built(p.swapchain.format)
                    .ok_or_else(|| Error::Unsupported("no present pipeline".into()))?;
                let screenshot = slot.readback.as_ref().filter(|_| p.screenshot);
                Some((image, pipeline, screenshot))
            }
            None => None,
        };
        let sync = present
            .as_ref()
            .map(|p| (p.acquired, &p.swapchain.rendered[p.index as usize]));
        // T4 `exact`: the frame stops after each view's layer-count step until its counts
        // are read, and goes on with the plan made again from them (the same steps up to
        // there: `FrontEnd::peeled`).
        let mut from = 0;
        let mut works = works;
        while let Some((count, view)) = planned.plan.next_count(from) {
            let steps = from..count + 1;
            let packet = &prepared.front.packet;
            // SAFETY: the submission is waited for before this returns, and what it
            // records outlives it (borrowed from outside the closure).
            unsafe {
                slot.recorder.submit_and_wait(|cmd| {
                    execute::record(
                        cmd,
                        &planned.plan,
                        (&works, steps),
                        packet,
                        &resources,
                        timestamps,
                    )
                })??
            };
            let counts = resources
                .count_readback
                .ok_or_else(|| Error::Unsupported("no layer-count readback".into()))?;
            let row = output.width as usize;
            prepared
                .front
                .peeled(&mut planned, view, counts.mapped(), row);
            works = planned.plan.works(&prepared.front.packet);
            from = count + 1;
        }
        let packet = &prepared.front.packet;
        let steps = from..planned.plan.steps.len();
        // SAFETY: what the frame records is kept until the slot's fence: the scene buffers,
        // targets, atlas and volume buffers by the `slot.keep` calls just below (before the
        // slot can be waited for again), the slot's own buffers, sets and query pool by the
        // slot, and the pipelines, layouts, samplers and `no_atlas` by the renderer, whose
        // Drop waits for every slot first (and `pipelines.prepare` only adds pipelines); a
        // window's swapchain image and semaphores by the caller (`submit_presenting`).
        unsafe {
            slot.recorder.submit_synced(sync, |cmd| {
                let plan = &planned.plan;
                execute::record(cmd, plan, (&works, steps), packet, &resources, timestamps)?;
                if let Some((image, pipeline, screenshot)) = onto {
                    present::record(cmd, pipeline, &targets.encoded, image, screenshot);
                }
                Ok(())
            })?
        };
        let record_ms = t.elapsed().as_secs_f64() * 1e3;
        slot.keep(prepared.buffers.clone());
        slot.keep(targets);
        if let (Some(_), Some((_, a))) = (&packet.atlas, &prepared.atlas) {
            slot.keep(a.clone());
        }
        if let Some(v) = &prepared.volume_buffers {
            slot.keep(v.clone());
        }

        let frame = self.next_frame;
        self.next_frame += 1;
        self.counters.frames += 1;
        self.in_flight[index] = Some(InFlight {
            frame,
            width: output.width,
            height: output.height,
            read,
            bgr: present
                .as_ref()
                .is_some_and(|p| p.swapchain.format == crate::vk::Format::B8G8R8A8_UNORM),
            stencil,
            steps: planned.steps,
            started,
            cpu_ms: vec![
                ("wait for the slot".into(), waited_ms),
                ("plan (packet + volume extraction)".into(), planned.plan_ms),
                (
                    "shadow-volume extraction".into(),
                    packet.volume_lights.iter().map(|l| l.extract_ms).sum(),
                ),
                ("pipelines".into(), pipelines_ms),
                ("frame upload".into(), upload_ms),
                ("record + submit".into(), record_ms),
            ],
            counts: planned.counts,
            plan_ms: planned.plan_ms,
            backend_cpu_ms: pipelines_ms + upload_ms + record_ms,
        });
        if let Some(f) = self.in_flight[index].as_mut() {
            for lv in &packet.volume_lights {
                f.cpu_ms.push((
                    format!("light {}: volume extraction", lv.scene_light),
                    lv.extract_ms,
                ));
            }
        }
        Ok(FrameTicket(frame))
    }
}
