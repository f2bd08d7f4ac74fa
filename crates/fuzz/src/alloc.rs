//! A counting global allocator: the system allocator plus the bytes live now and the most live
//! since the last [`CountingAlloc::reset_peak`], so a harness can bound the memory one input
//! takes. Requests above [`CountingAlloc::set_refuse_above`] are refused (null, which ends the
//! process through the allocation error handler) after a note naming the input in flight, so a
//! reader that believes a header claiming 10^9 cells cannot take the machine down with it.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::io::Write;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The system allocator, counted.
pub struct CountingAlloc {
    live: AtomicUsize,
    peak: AtomicUsize,
    refuse_above: AtomicUsize,
    /// The input in flight, for the note on a refused request.
    in_flight: AtomicUsize,
}

impl CountingAlloc {
    /// A counter with nothing counted yet and no refusal limit.
    pub const fn new() -> Self {
        Self {
            live: AtomicUsize::new(0),
            peak: AtomicUsize::new(0),
            refuse_above: AtomicUsize::new(usize::MAX),
            in_flight: AtomicUsize::new(usize::MAX),
        }
    }

    /// Bytes allocated and not yet freed.
    pub fn live_bytes(&self) -> usize {
        self.live.load(Ordering::Relaxed)
    }

    /// The most bytes live at once since the last reset.
    pub fn peak_bytes(&self) -> usize {
        self.peak.load(Ordering::Relaxed)
    }

    /// Starts a new peak from the bytes live now; returns them.
    pub fn reset_peak(&self) -> usize {
        let live = self.live.load(Ordering::Relaxed);
        self.peak.store(live, Ordering::Relaxed);
        live
    }

    /// Refuse any single request above `bytes`.
    pub fn set_refuse_above(&self, bytes: usize) {
        self.refuse_above.store(bytes, Ordering::Relaxed);
    }

    /// Names the input in flight (its index) for the note on a refused request.
    pub fn set_in_flight(&self, index: usize) {
        self.in_flight.store(index, Ordering::Relaxed);
    }

    fn counted(&self, size: usize) {
        let live = self.live.fetch_add(size, Ordering::Relaxed) + size;
        self.peak.fetch_max(live, Ordering::Relaxed);
    }

    /// Writes the refusal note without allocating.
    fn refuse(&self, size: usize) {
        let mut buf = [0u8; 128];
        let mut n = 0;
        for part in [
            &b"antnav-fuzz: refused an allocation of "[..],
            digits(size, &mut [0u8; 20]),
            b" bytes for input #",
            digits(self.in_flight.load(Ordering::Relaxed), &mut [0u8; 20]),
            b"\n",
        ] {
            let take = part.len().min(buf.len() - n);
            buf[n..n + take].copy_from_slice(&part[..take]);
            n += take;
        }
        let _ = std::io::stderr().write_all(&buf[..n]);
    }
}

impl Default for CountingAlloc {
    fn default() -> Self {
        Self::new()
    }
}

/// The decimal digits of `v`, written into `buf` without allocating.
fn digits(mut v: usize, buf: &mut [u8; 20]) -> &[u8] {
    let mut i = buf.len();
    loop {
        i -= 1;
        buf[i] = b'0' + (v % 10) as u8;
        v /= 10;
        if v == 0 {
            break;
        }
    }
    &buf[i..]
}

// SAFETY: every call forwards to `System` with the same layout and pointer; the counters are
// atomics and never affect what is allocated, apart from refusing a request (returning null,
// which `GlobalAlloc` allows).
unsafe impl GlobalAlloc for CountingAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if layout.size() > self.refuse_above.load(Ordering::Relaxed) {
            self.refuse(layout.size());
            return std::ptr::null_mut();
        }
        // SAFETY: forwarded with the caller's layout.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            self.counted(layout.size());
        }
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        if layout.size() > self.refuse_above.load(Ordering::Relaxed) {
            self.refuse(layout.size());
            return std::ptr::null_mut();
        }
        // SAFETY: forwarded with the caller's layout.
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            self.counted(layout.size());
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System` with this layout.
        unsafe { System.dealloc(ptr, layout) };
        self.live.fetch_sub(layout.size(), Ordering::Relaxed);
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if new_size > self.refuse_above.load(Ordering::Relaxed) {
            self.refuse(new_size);
            return std::ptr::null_mut();
        }
        // SAFETY: `ptr` came from `System` with this layout; forwarded unchanged.
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            self.live.fetch_sub(layout.size(), Ordering::Relaxed);
            self.counted(new_size);
        }
        p
    }
}
