//! Choosing a memory type by its property flags.
//!
//! Manual allocation is enough for the smoke test; the renderer proper will use `gpu-allocator`.

use ash::vk;

use super::error::RenderError;

/// The index of a memory type allowed by `type_bits` that has every flag of `required`.
///
/// Among the allowed types, one that also has every flag of `preferred` wins; else the first
/// type (in the device's order, which Vulkan sorts best first) that has `required`.
#[must_use]
pub(crate) fn find_memory_type(
    properties: &vk::PhysicalDeviceMemoryProperties,
    type_bits: u32,
    required: vk::MemoryPropertyFlags,
    preferred: vk::MemoryPropertyFlags,
) -> Option<u32> {
    let allowed = || {
        properties
            .memory_types_as_slice()
            .iter()
            .enumerate()
            .filter(move |(index, _)| type_bits & (1u32 << index) != 0)
    };
    let with = |flags: vk::MemoryPropertyFlags| {
        allowed()
            .find(|(_, memory_type)| memory_type.property_flags.contains(flags))
            .map(|(index, _)| index)
    };
    with(required | preferred)
        .or_else(|| with(required))
        .and_then(|index| u32::try_from(index).ok())
}

/// Like [`find_memory_type`], but a missing type is [`RenderError::NoSuitableMemoryType`].
pub(crate) fn require_memory_type(
    properties: &vk::PhysicalDeviceMemoryProperties,
    requirements: &vk::MemoryRequirements,
    required: vk::MemoryPropertyFlags,
    preferred: vk::MemoryPropertyFlags,
    resource: &'static str,
) -> Result<u32, RenderError> {
    find_memory_type(
        properties,
        requirements.memory_type_bits,
        required,
        preferred,
    )
    .ok_or(RenderError::NoSuitableMemoryType {
        resource,
        required,
        type_bits: requirements.memory_type_bits,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    type F = vk::MemoryPropertyFlags;

    fn properties(types: &[F]) -> vk::PhysicalDeviceMemoryProperties {
        let types: Vec<vk::MemoryType> = types
            .iter()
            .map(|&property_flags| vk::MemoryType {
                property_flags,
                heap_index: 0,
            })
            .collect();
        vk::PhysicalDeviceMemoryProperties::default().memory_types(&types)
    }

    #[test]
    fn picks_by_required_then_preferred_flags() {
        let props = properties(&[
            F::DEVICE_LOCAL,
            F::HOST_VISIBLE | F::HOST_COHERENT,
            F::HOST_VISIBLE | F::HOST_COHERENT | F::HOST_CACHED,
        ]);
        let host = F::HOST_VISIBLE | F::HOST_COHERENT;
        assert_eq!(
            find_memory_type(&props, 0b111, F::DEVICE_LOCAL, F::empty()),
            Some(0)
        );
        assert_eq!(find_memory_type(&props, 0b111, host, F::empty()), Some(1));
        assert_eq!(
            find_memory_type(&props, 0b111, host, F::HOST_CACHED),
            Some(2)
        );
        // The preference gives way when the resource does not allow the preferred type.
        assert_eq!(
            find_memory_type(&props, 0b011, host, F::HOST_CACHED),
            Some(1)
        );
    }

    #[test]
    fn respects_type_bits_and_reports_a_missing_type() {
        let props = properties(&[F::DEVICE_LOCAL, F::HOST_VISIBLE | F::HOST_COHERENT]);
        assert_eq!(
            find_memory_type(&props, 0b01, F::HOST_VISIBLE, F::empty()),
            None
        );
        let requirements = vk::MemoryRequirements {
            size: 256,
            alignment: 64,
            memory_type_bits: 0b01,
        };
        let err = require_memory_type(
            &props,
            &requirements,
            F::HOST_VISIBLE,
            F::empty(),
            "readback buffer",
        )
        .unwrap_err();
        assert!(matches!(
            err,
            RenderError::NoSuitableMemoryType {
                resource: "readback buffer",
                type_bits: 0b01,
                ..
            }
        ));
    }
}
