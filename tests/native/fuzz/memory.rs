//! The fuzzer's heap counter: a global allocator that counts the live heap bytes of each
//! thread and their peak. The counts are per thread because the whole native test binary
//! shares this allocator and runs tests in parallel: the fuzz thread's peak is its own.
//! The counters are `const`-initialised thread-locals without destructors, so reading them
//! never allocates.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    /// Bytes allocated minus bytes freed by this thread (negative when it frees what another
    /// thread allocated).
    static LIVE: Cell<isize> = const { Cell::new(0) };
    static PEAK: Cell<isize> = const { Cell::new(0) };
}

fn grow(n: usize) {
    let _ = LIVE.try_with(|live| {
        let now = live.get().saturating_add_unsigned(n);
        live.set(now);
        let _ = PEAK.try_with(|peak| peak.set(peak.get().max(now)));
    });
}

fn shrink(n: usize) {
    let _ = LIVE.try_with(|live| live.set(live.get().saturating_sub_unsigned(n)));
}

/// Starts a measurement on this thread: the peak restarts from the live bytes, returned.
pub fn start() -> isize {
    let live = LIVE.with(Cell::get);
    PEAK.with(|peak| peak.set(live));
    live
}

/// The largest growth of this thread's heap since `start` returned `before`.
pub fn peak_since(before: isize) -> usize {
    PEAK.with(Cell::get).saturating_sub(before).max(0) as usize
}

struct Counting;

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(l) };
        if !p.is_null() {
            grow(l.size());
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) };
        shrink(l.size());
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, new: usize) -> *mut u8 {
        let q = unsafe { System.realloc(p, l, new) };
        if !q.is_null() {
            if new >= l.size() {
                grow(new - l.size());
            } else {
                shrink(l.size() - new);
            }
        }
        q
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

#[test]
fn the_counter_sees_this_threads_allocations_only() {
    let before = start();
    let other = std::thread::spawn(|| std::hint::black_box(vec![0u8; 8 << 20]).len());
    let big = other.join().unwrap_or(0);
    assert_eq!(big, 8 << 20);
    assert!(
        peak_since(before) < 1 << 20,
        "another thread's 8 MB counted here"
    );
    let mine = std::hint::black_box(vec![1u8; 4 << 20]);
    assert!(peak_since(before) >= 4 << 20, "{}", peak_since(before));
    drop(mine);
}
