// ordered_sink: bands 0..count-1 are produced in parallel on Core's thread pool and handed
// to a consumer strictly in order, with at most `slots` bands in flight, so a sequential
// encoder (PNG, JPEG) can be fed a lazily computed image in bounded memory.
//
//   std::vector<Band> buf(slots);
//   ordered_sink(bands, slots,
//       [&](std::size_t k, std::size_t s) { compute(k, buf[s]); },   // any worker, in parallel
//       [&](std::size_t k, std::size_t s) { encode(buf[s]); },       // k = 0, 1, 2, ... one at a time
//       options);
//
// Slot s = k % slots holds band k from produce(k, s) until consume(k, s) returns; produce of
// band k waits until band k - slots has been consumed. Not tied to images or files: it may
// move to Image/ beside the rasterizers.
#ifndef VW_FILEIO_ORDEREDSINK_H
#define VW_FILEIO_ORDEREDSINK_H

#include <cstddef>
#include <functional>

namespace vw {

class ProgressCallback;

struct OrderedSinkOptions {
  int num_threads = 0;                         ///< 0: Thread::default_num_threads()
  ProgressCallback const* progress = nullptr;  ///< told the fraction of bands consumed
};

/// The number of slots for num_threads producers (0: the default count): two bands per
/// thread, so the producers keep busy while the consumer works through the oldest one.
std::size_t ordered_sink_slots(int num_threads);

/// Runs produce(k, k % slots) for every k in [0, count), in parallel, and consume(k, k %
/// slots) for each k in increasing order, never two at once (on whichever thread finished the
/// band it waits for). If either throws, no further band starts, nothing more is consumed,
/// and the first exception is rethrown once the running calls return. When
/// options.progress asks to abort, no further band starts; report_aborted() is called and
/// vw::Aborted thrown. Progress is the fraction of bands consumed, then report_finished().
void ordered_sink(std::size_t count, std::size_t slots, std::function<void(std::size_t, std::size_t)> const& produce,
                  std::function<void(std::size_t, std::size_t)> const& consume, OrderedSinkOptions const& options = {});

} // namespace vw

#endif // VW_FILEIO_ORDEREDSINK_H
