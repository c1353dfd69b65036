//! The binary's memory allocator: mimalloc, tuned to give memory back as soon as it is free.
//!
//! The matcher makes and drops many small, short-lived blocks (partial matches, activations,
//! index buckets). mimalloc serves them from per-size free lists: on the Manners benchmark it
//! ran about a fifth fewer instructions than glibc's allocator (callgrind). Its defaults keep
//! freed pages committed for a while and commit whole arenas up front, which more than doubled
//! peak memory there; with immediate purging and no eager arena commit peak memory is as
//! glibc's and the speed stays.

#[global_allocator]
static ALLOCATOR: Mimalloc = Mimalloc;

/// mimalloc as the global allocator. The `mimalloc` crate's allocator asks for every block
/// through mimalloc's aligned entry points, which test the alignment before they reach the
/// free list; almost every Rust block needs no more than the 8 bytes that every mimalloc
/// block has (its sizes are multiples of the word), so those go through `mi_malloc` and
/// `mi_realloc` straight away (an allocation is 5-7% of an RCLL game's instructions).
struct Mimalloc;

/// The alignment every mimalloc block has, whatever its size.
const WORD_ALIGNED: usize = std::mem::size_of::<usize>();

// SAFETY: every block comes from mimalloc with at least the layout's alignment (checked
// against WORD_ALIGNED, or asked of the aligned entry points), and goes back to it.
unsafe impl std::alloc::GlobalAlloc for Mimalloc {
    #[inline]
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        // SAFETY: mimalloc's allocation functions accept any size and power-of-two alignment.
        unsafe {
            allocate(
                layout,
                libmimalloc_sys::mi_malloc,
                libmimalloc_sys::mi_malloc_aligned,
            )
        }
    }

    #[inline]
    unsafe fn alloc_zeroed(&self, layout: std::alloc::Layout) -> *mut u8 {
        // SAFETY: as for `alloc`.
        unsafe {
            allocate(
                layout,
                libmimalloc_sys::mi_zalloc,
                libmimalloc_sys::mi_zalloc_aligned,
            )
        }
    }

    #[inline]
    unsafe fn dealloc(&self, ptr: *mut u8, _layout: std::alloc::Layout) {
        // SAFETY: `ptr` came from this allocator, so from mimalloc.
        unsafe { libmimalloc_sys::mi_free(ptr.cast()) }
    }

    #[inline]
    unsafe fn realloc(&self, ptr: *mut u8, layout: std::alloc::Layout, new_size: usize) -> *mut u8 {
        // SAFETY: `ptr` came from this allocator with `layout`; mimalloc keeps the block's
        // alignment when it grows or moves it through the matching entry point.
        unsafe {
            match layout.align() <= WORD_ALIGNED {
                true => libmimalloc_sys::mi_realloc(ptr.cast(), new_size).cast(),
                false => {
                    libmimalloc_sys::mi_realloc_aligned(ptr.cast(), new_size, layout.align()).cast()
                }
            }
        }
    }
}

/// A block for `layout` from `plain` (size only) when a word's alignment is enough, else from
/// `aligned` (size, alignment).
///
/// # Safety
/// Both must be mimalloc allocation functions of that shape.
#[inline]
unsafe fn allocate(
    layout: std::alloc::Layout,
    plain: unsafe extern "C" fn(usize) -> *mut std::ffi::c_void,
    aligned: unsafe extern "C" fn(usize, usize) -> *mut std::ffi::c_void,
) -> *mut u8 {
    // SAFETY: the caller passes mimalloc's functions, which take any size and any
    // power-of-two alignment (a layout's alignment is one).
    unsafe {
        match layout.align() <= WORD_ALIGNED {
            true => plain(layout.size()).cast(),
            false => aligned(layout.size(), layout.align()).cast(),
        }
    }
}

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
    /// mimalloc 3's process-wide heap (libmimalloc-sys declares it for version 2 only).
    fn mi_heap_main() -> *mut libmimalloc_sys::mi_heap_t;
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
    clipsx_runtime::memory::set_probe(clipsx_runtime::memory::MemoryProbe {
        in_use: heap_in_use,
        release,
    });
}

/// The bytes and number of the blocks in use in mimalloc's main heap (every thread's, in
/// mimalloc 3), from mimalloc's own page accounting: a walk of the heap's pages, done only
/// when asked, so allocation itself costs nothing more.
fn heap_in_use() -> (u64, u64) {
    unsafe extern "C" fn area(
        _heap: *const libmimalloc_sys::mi_heap_t,
        area: *const libmimalloc_sys::mi_heap_area_t,
        _block: *mut std::ffi::c_void,
        _block_size: usize,
        arg: *mut std::ffi::c_void,
    ) -> bool {
        // SAFETY: mimalloc passes a valid area for the duration of the call, and `arg` is
        // the `(u64, u64)` that `heap_in_use` lends for the duration of the visit.
        unsafe {
            let total = &mut *arg.cast::<(u64, u64)>();
            let area = &*area;
            // `used` counts the area's allocated blocks.
            total.0 += (area.used * area.block_size) as u64;
            total.1 += area.used as u64;
        }
        true
    }
    let mut total = (0u64, 0u64);
    // SAFETY: the main heap lives as long as the process; the visitor only reads the areas
    // and writes `total`, which outlives the call.
    unsafe {
        libmimalloc_sys::mi_collect(false);
        libmimalloc_sys::mi_heap_visit_blocks(
            mi_heap_main(),
            false,
            Some(area),
            (&mut total as *mut (u64, u64)).cast(),
        );
    }
    total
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
