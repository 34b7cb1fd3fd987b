//! A VkPipelineCache kept on disk between runs, so that a driver which caches its compiled
//! pipelines can skip compiling them again. The file is read when the device is made (if its
//! header says it was written by this very device and driver), handed to every pipeline
//! creation, and written back, whole into a temporary file and then renamed over the old one,
//! when the renderer is dropped and when the device goes.
//!
//! Where: `SENKA_PIPELINE_CACHE` (a directory, or `off`), else `$XDG_CACHE_HOME/senka`,
//! else `$HOME/.cache/senka`; one file per device, `pipelines-VENDOR-DEVICE.bin`. The cache
//! is an optimisation only: a missing, unreadable, foreign or read-only cache is at most a
//! warning, never an error.

use ash::vk;
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// The environment variable that names the cache directory (`off`: no cache on disk).
pub const PIPELINE_CACHE_ENV: &str = "SENKA_PIPELINE_CACHE";

/// Where the pipeline cache lives on disk.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum PipelineCacheDir {
    /// No file: every process starts with an empty cache (what tests and library users get
    /// unless they ask, so that nothing writes into a user's cache directory unasked).
    #[default]
    Off,
    /// Files in this directory (tests pass their own temporary one).
    At(PathBuf),
}

impl PipelineCacheDir {
    /// What `senka` uses: `SENKA_PIPELINE_CACHE` (`off`, `0` or empty: none), else
    /// `$XDG_CACHE_HOME/senka`, else `$HOME/.cache/senka`, else none.
    pub fn from_env() -> PipelineCacheDir {
        PipelineCacheDir::from_vars(|name| std::env::var_os(name))
    }

    /// [`PipelineCacheDir::from_env`] with `var` for the environment (a test passes its own).
    pub fn from_vars(var: impl Fn(&str) -> Option<OsString>) -> PipelineCacheDir {
        if let Some(v) = var(PIPELINE_CACHE_ENV) {
            return match v.to_str().map(str::trim) {
                Some("" | "off" | "0") => PipelineCacheDir::Off,
                _ => PipelineCacheDir::At(PathBuf::from(v)),
            };
        }
        // The XDG base directory specification: a relative XDG_CACHE_HOME is to be ignored.
        let var = |name: &str| var(name).filter(|v| !v.is_empty());
        let xdg = var("XDG_CACHE_HOME")
            .map(PathBuf::from)
            .filter(|p| p.is_absolute());
        match xdg.or_else(|| var("HOME").map(|h| Path::new(&h).join(".cache"))) {
            Some(base) => PipelineCacheDir::At(base.join("senka")),
            None => PipelineCacheDir::Off,
        }
    }
}

/// What the header of a cache file must hold to be this device's: the fields of the Vulkan
/// specification's VkPipelineCacheHeaderVersionOne that name the device and driver.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CacheIdentity {
    pub vendor_id: u32,
    pub device_id: u32,
    /// `VkPhysicalDeviceProperties::pipelineCacheUUID`: the driver build and its settings.
    pub uuid: [u8; 16],
}

/// Bytes of VkPipelineCacheHeaderVersionOne: header size, version, vendor id, device id
/// (4 bytes each, little-endian on every platform Vulkan runs on here) and the 16-byte UUID.
pub const HEADER_BYTES: usize = 32;

/// VK_PIPELINE_CACHE_HEADER_VERSION_ONE.
const HEADER_VERSION_ONE: u32 = 1;

/// Whether `data` (a cache file's contents) starts with a header this device wrote: `Err`
/// says why not, for the warning.
pub fn check_header(data: &[u8], expected: &CacheIdentity) -> Result<(), String> {
    if data.len() < HEADER_BYTES {
        return Err(format!(
            "{} bytes, shorter than the {HEADER_BYTES}-byte header",
            data.len()
        ));
    }
    let word = |i: usize| u32::from_le_bytes(data[4 * i..4 * i + 4].try_into().expect("4"));
    let (size, version) = (word(0), word(1));
    if (size as usize) < HEADER_BYTES || size as usize > data.len() {
        return Err(format!(
            "header size {size} (at least {HEADER_BYTES}, at most the file's {})",
            data.len()
        ));
    }
    if version != HEADER_VERSION_ONE {
        return Err(format!(
            "header version {version}, not {HEADER_VERSION_ONE}"
        ));
    }
    let found = CacheIdentity {
        vendor_id: word(2),
        device_id: word(3),
        uuid: data[16..32].try_into().expect("16"),
    };
    if found.vendor_id != expected.vendor_id || found.device_id != expected.device_id {
        return Err(format!(
            "written for device {:04x}:{:04x}, this is {:04x}:{:04x}",
            found.vendor_id, found.device_id, expected.vendor_id, expected.device_id
        ));
    }
    if found.uuid != expected.uuid {
        return Err("written by another driver build (pipelineCacheUUID differs)".into());
    }
    Ok(())
}

/// The device's cache and the file it is kept in.
pub(crate) struct DiskCache {
    pub raw: vk::PipelineCache,
    /// `None`: the cache lives in memory only.
    file: Option<PathBuf>,
    /// Bytes of the file the cache started from (0: it started empty).
    pub loaded_bytes: usize,
    /// Pipelines created through the cache since it was last written.
    unsaved: AtomicU64,
}

impl DiskCache {
    /// The cache for this device, started from its file in `dir` when that is valid. Never
    /// fails: without a cache object (the driver refused one) pipelines are made without.
    pub fn open(
        device: &ash::Device,
        properties: &vk::PhysicalDeviceProperties,
        dir: &PipelineCacheDir,
    ) -> DiskCache {
        let identity = identity(properties);
        let file = match dir {
            PipelineCacheDir::Off => None,
            PipelineCacheDir::At(d) => Some(d.join(format!(
                "pipelines-{:04x}-{:04x}.bin",
                identity.vendor_id, identity.device_id
            ))),
        };
        let data = file
            .as_deref()
            .and_then(|f| read_valid(f, &identity))
            .unwrap_or_default();
        let create = |data: &[u8]| {
            let info = vk::PipelineCacheCreateInfo::default().initial_data(data);
            // SAFETY: a valid create info on a live device; `data` outlives the call, and its
            // header was checked against this device (the driver checks the rest).
            unsafe { device.create_pipeline_cache(&info, None) }
        };
        let (raw, loaded_bytes) = match create(&data) {
            Ok(raw) => (raw, data.len()),
            Err(e) if !data.is_empty() => {
                log::warn!(
                    "pipeline cache: the driver refused the file's data ({e:?}); starting empty"
                );
                (create(&[]).unwrap_or_default(), 0)
            }
            Err(_) => (vk::PipelineCache::null(), 0),
        };
        DiskCache {
            raw,
            file,
            loaded_bytes,
            unsaved: AtomicU64::new(0),
        }
    }

    pub fn created_pipeline(&self) {
        self.unsaved.fetch_add(1, Ordering::Relaxed);
    }

    pub fn file(&self) -> Option<&Path> {
        self.file.as_deref()
    }

    /// Writes the cache to its file if pipelines were made since it was last written. A
    /// failure is a warning: the next run starts from the old file, or from nothing.
    pub fn save(&self, device: &ash::Device) {
        let Some(file) = &self.file else { return };
        if self.raw == vk::PipelineCache::null() || self.unsaved.swap(0, Ordering::Relaxed) == 0 {
            return;
        }
        // SAFETY: the cache belongs to this device; the driver synchronises its own
        // pipeline caches (none was made externally synchronised).
        let data = match unsafe { device.get_pipeline_cache_data(self.raw) } {
            Ok(d) => d,
            Err(e) => {
                log::warn!("pipeline cache: vkGetPipelineCacheData failed ({e:?}); not written");
                return;
            }
        };
        if let Err(e) = write_atomically(file, &data) {
            log::warn!("pipeline cache: cannot write {}: {e}", file.display());
        }
    }

    /// # Safety
    /// Once, after every pipeline creation that used it has returned.
    pub unsafe fn destroy(&self, device: &ash::Device) {
        if self.raw != vk::PipelineCache::null() {
            device.destroy_pipeline_cache(self.raw, None);
        }
    }
}

pub(crate) fn identity(p: &vk::PhysicalDeviceProperties) -> CacheIdentity {
    CacheIdentity {
        vendor_id: p.vendor_id,
        device_id: p.device_id,
        uuid: p.pipeline_cache_uuid,
    }
}

/// The file's contents when its header is this device's; a missing file is silent (the
/// first run), anything else wrong with it a warning. Read as every input is
/// (`files::read`): a regular file only, within `config::MAX_PIPELINE_CACHE_BYTES`, checked
/// before it is opened, so a link to `/dev/zero` or a FIFO there is refused at once (the
/// metadata's size was trusted before: 0 for a device, and the read never ended).
fn read_valid(file: &Path, identity: &CacheIdentity) -> Option<Vec<u8>> {
    if matches!(std::fs::metadata(file), Err(e) if e.kind() == std::io::ErrorKind::NotFound) {
        return None;
    }
    let data = crate::files::read(file, &crate::files::PIPELINE_CACHE)
        .map_err(|e| log::warn!("pipeline cache: ignoring {}: {e}", file.display()))
        .ok()?;
    match check_header(&data, identity) {
        Ok(()) => Some(data),
        Err(why) => {
            log::warn!("pipeline cache: ignoring {}: {why}", file.display());
            None
        }
    }
}

/// `data` into `file`: written whole into a temporary file beside it, then renamed over it,
/// so that a reader (another senka starting) sees the old file or the new, never half of one.
fn write_atomically(file: &Path, data: &[u8]) -> std::io::Result<()> {
    let dir = file.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let mut tmp = tempfile::NamedTempFile::new_in(dir)?;
    std::io::Write::write_all(&mut tmp, data)?;
    tmp.persist(file).map_err(|e| e.error)?;
    Ok(())
}

impl super::Context {
    /// Writes the pipeline cache to its file now if pipelines were made since it was last
    /// written (the renderer does when it is dropped; the device does when it goes).
    pub fn save_pipeline_cache(&self) {
        self.shared.pipeline_cache.save(&self.shared.device);
    }

    /// The file the pipeline cache is kept in, `None` when it is kept in memory only.
    pub fn pipeline_cache_file(&self) -> Option<PathBuf> {
        self.shared.pipeline_cache.file().map(Path::to_path_buf)
    }

    /// Bytes of the cache file this device started from (0: none, or it was not valid).
    pub fn pipeline_cache_loaded_bytes(&self) -> usize {
        self.shared.pipeline_cache.loaded_bytes
    }

    /// What a cache file's header must say to be read by this device.
    pub fn pipeline_cache_identity(&self) -> CacheIdentity {
        identity(&self.shared.properties)
    }
}
