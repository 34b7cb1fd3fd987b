//! Facts of the Vulkan specification that the CPU side relies on (not tunables: they are
//! what every conforming device does).

/// The standard 4-sample positions within a pixel, y down (Vulkan specification,
/// "Multisampling", standard sample locations): where the reference backend casts the rays
/// that a 4x multisampled pixel averages.
pub const MSAA4_POSITIONS: [[f32; 2]; 4] = [
    [0.375, 0.125],
    [0.875, 0.375],
    [0.125, 0.625],
    [0.625, 0.875],
];
