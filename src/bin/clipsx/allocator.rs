//! The binary's memory allocator: mimalloc, tuned to give memory back as soon as it is free.
//!
//! The matcher makes and drops many small, short-lived blocks (partial matches, activations,
//! index buckets). mimalloc serves them from per-size free lists: on the Manners benchmark it
//! ran about a fifth fewer instructions than glibc's allocator (callgrind). Its defaults keep
//! freed pages committed for a while and commit whole arenas up front, which more than doubled
//! peak memory there; with immediate purging and no eager arena commit peak memory is as
//! glibc's and the speed stays.

use clipsx_runtime::memory::Counting;

/// mimalloc, with the per-thread count of live bytes and blocks `mem-used` and
/// `mem-requests` report.
#[global_allocator]
static ALLOCATOR: Counting<mimalloc::MiMalloc> = Counting(mimalloc::MiMalloc);

/// mimalloc 3's option numbers (`mi_option_e` in the bundled `mimalloc.h` of
/// libmimalloc-sys 0.1.49, whose version Cargo.lock pins; the crate names only some).
const ARENA_EAGER_COMMIT: libmimalloc_sys::mi_option_t = 4;
const PURGE_DELAY: libmimalloc_sys::mi_option_t = 15;

/// Applies the settings. It must run before the first allocation, which reserves the first
/// arena, so on Linux it runs as an early constructor (before `main` and before the Rust
/// runtime allocates anything). An option set in the environment (`MIMALLOC_ARENA_EAGER_COMMIT`,
/// `MIMALLOC_PURGE_DELAY`) is left as the environment set it.
extern "C" fn configure() {
    for (option, variable) in [
        (ARENA_EAGER_COMMIT, c"MIMALLOC_ARENA_EAGER_COMMIT"),
        (PURGE_DELAY, c"MIMALLOC_PURGE_DELAY"),
    ] {
        // SAFETY: `getenv` reads the environment without allocating; nothing writes the
        // environment this early. Setting an option by its number has no memory-safety
        // requirements.
        unsafe {
            if libc_getenv(variable.as_ptr()).is_null() {
                libmimalloc_sys::mi_option_set(option, 0);
            }
        }
    }
}

extern "C" {
    #[link_name = "getenv"]
    fn libc_getenv(name: *const std::ffi::c_char) -> *const std::ffi::c_char;
}

#[cfg(target_os = "linux")]
#[used]
#[link_section = ".init_array.00100"]
static CONFIGURE: extern "C" fn() = configure;

/// Where constructors are not available the settings are applied first thing in `main`
/// (they then miss the first arena, which only costs some memory).
pub fn configure_late() {
    #[cfg(not(target_os = "linux"))]
    configure();
}

/// Registers the probe `mem-used`, `mem-requests` and `release-mem` ask (see
/// `clipsx_runtime::memory`).
pub fn register_probe() {
    clipsx_runtime::memory::set_probe(Counting::<mimalloc::MiMalloc>::probe(release));
}

/// Makes mimalloc give its free pages back to the system; the committed bytes that fell.
fn release() -> u64 {
    let committed = || {
        let mut commit = 0usize;
        let mut ignored = [0usize; 7];
        let [a, b, c, d, e, f, g] = &mut ignored;
        // SAFETY: every pointer is to a live local usize that mi_process_info writes.
        unsafe { libmimalloc_sys::mi_process_info(a, b, c, d, e, &mut commit, f, g) };
        commit as u64
    };
    let before = committed();
    // SAFETY: collecting has no preconditions; it only frees what mimalloc holds unused.
    unsafe { libmimalloc_sys::mi_collect(true) };
    before.saturating_sub(committed())
}
