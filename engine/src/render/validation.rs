//! The Khronos validation layer and the debug messenger that counts what it reports.
//!
//! Validation is on in debug builds and whenever `WALKEDIT_VALIDATION=1`, provided the layer
//! `VK_LAYER_KHRONOS_validation` is installed (`apt-get install vulkan-validationlayers`). Its
//! messages reach a `VK_EXT_debug_utils` messenger whose callback prints each one to stderr and
//! counts errors and warnings in [`MessageCounters`], which the context owns; tests assert that
//! the error count stays zero (DESIGN §8: a validation error fails a test).
//!
//! The same messenger description is chained into `VkInstanceCreateInfo`, so messages from
//! `vkCreateInstance` and `vkDestroyInstance` are counted too.

use std::ffi::{c_void, CStr};
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::Arc;

use ash::vk;

use super::error::{RenderError, VkResultExt};

/// The name of the Khronos validation layer.
pub(crate) const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// Whether to load the Khronos validation layer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Validation {
    /// Never load the layer.
    Off,
    /// Load the layer when it is installed; run without it otherwise.
    IfAvailable,
}

impl Validation {
    /// The build's default: [`Validation::IfAvailable`] in debug builds, else [`Validation::Off`].
    #[must_use]
    pub fn build_default() -> Self {
        if cfg!(debug_assertions) {
            Self::IfAvailable
        } else {
            Self::Off
        }
    }

    /// The build default, turned on by the environment variable `WALKEDIT_VALIDATION=1`.
    #[must_use]
    pub fn from_env() -> Self {
        Self::from_setting(std::env::var("WALKEDIT_VALIDATION").ok().as_deref())
    }

    /// The build default, turned on when `setting` (the value of `WALKEDIT_VALIDATION`) is `1`.
    #[must_use]
    pub fn from_setting(setting: Option<&str>) -> Self {
        match setting.map(str::trim) {
            Some("1") => Self::IfAvailable,
            _ => Self::build_default(),
        }
    }
}

/// Counts of the messages the debug messenger received, shared with its callback.
#[derive(Debug, Default)]
pub(crate) struct MessageCounters {
    /// Messages of severity ERROR.
    errors: AtomicU32,
    /// Messages of severity WARNING.
    warnings: AtomicU32,
}

impl MessageCounters {
    /// Error messages so far.
    pub(crate) fn errors(&self) -> u32 {
        self.errors.load(Ordering::Relaxed)
    }

    /// Warning messages so far.
    pub(crate) fn warnings(&self) -> u32 {
        self.warnings.load(Ordering::Relaxed)
    }

    /// Counts one message of `severity`.
    fn record(&self, severity: vk::DebugUtilsMessageSeverityFlagsEXT) {
        if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) {
            self.errors.fetch_add(1, Ordering::Relaxed);
        } else if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING) {
            self.warnings.fetch_add(1, Ordering::Relaxed);
        }
    }
}

/// A live view of the validation message counts that outlives the context, so the messages
/// reported while the context is destroyed (objects leaked past `vkDestroyDevice`) are counted
/// too.
#[derive(Clone, Debug)]
pub struct ValidationCounts(pub(crate) Arc<MessageCounters>);

impl ValidationCounts {
    /// Validation errors reported so far.
    #[must_use]
    pub fn errors(&self) -> u32 {
        self.0.errors()
    }

    /// Validation warnings reported so far.
    #[must_use]
    pub fn warnings(&self) -> u32 {
        self.0.warnings()
    }
}

/// A messenger description (warnings and errors of every type) that reports into `counters`.
///
/// The returned struct holds a raw pointer to `counters`: whoever creates a messenger (or an
/// instance) from it must keep the counters alive until that messenger (or instance) is destroyed.
/// An [`Arc`] is used rather than a `Box` because moving a `Box` asserts unique access to its
/// contents, which would invalidate the pointer the callback holds.
pub(crate) fn messenger_info(
    counters: &Arc<MessageCounters>,
) -> vk::DebugUtilsMessengerCreateInfoEXT<'static> {
    vk::DebugUtilsMessengerCreateInfoEXT::default()
        .message_severity(
            vk::DebugUtilsMessageSeverityFlagsEXT::WARNING
                | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR,
        )
        .message_type(
            vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
        )
        .pfn_user_callback(Some(debug_callback))
        .user_data(Arc::as_ptr(counters).cast_mut().cast::<c_void>())
}

/// The debug-utils callback: prints the message to stderr and counts it.
///
/// # Safety
///
/// Called by the Vulkan loader only. `callback_data` must be null or point to a valid
/// `VkDebugUtilsMessengerCallbackDataEXT` for the duration of the call, and `user_data` must be
/// null or the pointer [`messenger_info`] stored, to [`MessageCounters`] that are still alive.
unsafe extern "system" fn debug_callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    types: vk::DebugUtilsMessageTypeFlagsEXT,
    callback_data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user_data: *mut c_void,
) -> vk::Bool32 {
    debug_assert!(!user_data.is_null(), "debug messenger without its counters");
    debug_assert!(
        !callback_data.is_null(),
        "debug message without callback data"
    );

    // SAFETY: by the contract above, a non-null `user_data` points to live `MessageCounters`
    // (kept alive by the `Arc` in `VulkanInstance` until the messenger and the instance are
    // destroyed). Only shared access is taken; the counters are atomics.
    if let Some(counters) = unsafe { user_data.cast::<MessageCounters>().cast_const().as_ref() } {
        counters.record(severity);
    }

    // SAFETY: by the contract above, a non-null `callback_data` is valid for this call, and its
    // `pMessage` / `pMessageIdName` are null or NUL-terminated strings (Vulkan spec).
    let (id, message) = unsafe {
        match callback_data.as_ref() {
            Some(data) => (data.message_id_name_as_c_str(), data.message_as_c_str()),
            None => (None, None),
        }
    };
    let id = id.map_or(std::borrow::Cow::Borrowed("-"), CStr::to_string_lossy);
    let message = message.map_or(std::borrow::Cow::Borrowed(""), CStr::to_string_lossy);
    eprintln!("[vulkan {severity:?} {types:?}] {id}: {message}");

    // The application must return VK_FALSE (the call that triggered the message goes on).
    vk::FALSE
}

/// A live debug-utils messenger. Destroyed explicitly by [`super::instance::VulkanInstance`]
/// before the instance (it needs the instance alive).
pub(crate) struct DebugMessenger {
    /// The `VK_EXT_debug_utils` instance functions.
    loader: ash::ext::debug_utils::Instance,
    /// The messenger handle.
    messenger: vk::DebugUtilsMessengerEXT,
}

impl DebugMessenger {
    /// Creates a messenger reporting into `counters` on `instance`.
    ///
    /// The caller keeps `counters` alive until [`DebugMessenger::destroy`] has run.
    pub(crate) fn new(
        entry: &ash::Entry,
        instance: &ash::Instance,
        counters: &Arc<MessageCounters>,
    ) -> Result<Self, RenderError> {
        let loader = ash::ext::debug_utils::Instance::new(entry, instance);
        let info = messenger_info(counters);
        // SAFETY: `instance` is a live instance created with VK_EXT_debug_utils enabled (the
        // caller only creates a messenger in that case); `info` is fully initialised and its
        // user data outlives the messenger by the caller's contract.
        let messenger = unsafe { loader.create_debug_utils_messenger(&info, None) }
            .vk("vkCreateDebugUtilsMessengerEXT")?;
        Ok(Self { loader, messenger })
    }

    /// Destroys the messenger; the instance must still be alive.
    pub(crate) fn destroy(&mut self) {
        // SAFETY: the messenger was created on the instance `loader` was made for, which the
        // caller keeps alive; it is destroyed once (the handle is nulled below).
        unsafe {
            self.loader
                .destroy_debug_utils_messenger(self.messenger, None)
        };
        self.messenger = vk::DebugUtilsMessengerEXT::null();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn environment_setting_turns_validation_on() {
        assert_eq!(Validation::from_setting(Some("1")), Validation::IfAvailable);
        assert_eq!(Validation::from_setting(None), Validation::build_default());
        assert_eq!(
            Validation::from_setting(Some("0")),
            Validation::build_default()
        );
        if cfg!(debug_assertions) {
            assert_eq!(Validation::build_default(), Validation::IfAvailable);
        }
    }

    #[test]
    fn counters_count_errors_and_warnings_apart() {
        let counters = MessageCounters::default();
        counters.record(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR);
        counters.record(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING);
        counters.record(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING);
        counters.record(vk::DebugUtilsMessageSeverityFlagsEXT::INFO);
        assert_eq!((counters.errors(), counters.warnings()), (1, 2));
    }

    #[test]
    fn callback_counts_through_user_data() {
        let counters = Arc::new(MessageCounters::default());
        let info = messenger_info(&counters);
        let data = vk::DebugUtilsMessengerCallbackDataEXT::default()
            .message_id_name(c"test-id")
            .message(c"a test message");
        let callback = info.pfn_user_callback.expect("callback set");
        // SAFETY: `data` is a valid callback-data struct for the call and `user_data` points to
        // `counters`, alive for the whole test.
        let ret = unsafe {
            callback(
                vk::DebugUtilsMessageSeverityFlagsEXT::ERROR,
                vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION,
                &data,
                info.p_user_data,
            )
        };
        assert_eq!(ret, vk::FALSE);
        assert_eq!(counters.errors(), 1);
    }
}
