#pragma once
// For libtorch on CPU (set_torch_threads calls it). glibc's malloc serves a block above its mmap
// threshold (128 KiB at start, raised as such blocks are freed, up to 32 MiB) with a fresh mmap,
// and gives freed memory at the top of the heap back to the system once more than the trim
// threshold is free. libtorch allocates and frees the same multi-megabyte tensors at every training
// step, so by default each step maps, faults in and unmaps them again: `train --epochs 3` on the
// default corpus took 690,000 minor page faults and 13.6 s of system time, against 121,000 and
// 9.1 s with the setting below, to the same checkpoint bit for bit (model/README.md "Training time").
// No torch headers here. Its test is in the model suite: AddressSanitizer replaces malloc.
namespace zsm {

// From now on blocks up to 32 MiB come from the heap, and freed heap memory is kept for reuse
// (returned to the system only above 1 GiB free), so the process' resident memory stays near its
// peak instead of falling back between steps; fragmentation can raise the peak a little (`train
// --epochs 2` on the default corpus: 483 MB against 479 MB). Returns false when malloc refused a
// setting.
bool retain_freed_heap_memory();

}  // namespace zsm
