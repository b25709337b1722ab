#pragma once
// Large buffers (volumes, atlases, light): backed by transparent huge pages where the OS offers them. On
// virtual machines a 4 KiB page fault costs about 10 us (measured here: 0.24 s to first touch 72 MB), and a
// TF change allocates hundreds of MB, so 2 MiB pages take a large share off every update's fixed cost.
#include <cstddef>
#include <memory>
#include <vector>

namespace lao {

// Asks for huge pages over the whole 2 MiB pages inside [p, p + bytes); call before the first touch.
void adviseHugePages(const void* p, std::size_t bytes);

// v = n copies of fill, in a fresh allocation advised as above.
template <typename T> void assignLarge(std::vector<T>& v, std::size_t n, const T& fill) {
  std::vector<T>().swap(v);
  v.reserve(n);
  adviseHugePages(v.data(), n * sizeof(T));
  v.assign(n, fill);
}

// Drops `p` on a background thread. Freeing hundreds of MB takes 0.1 s and more (page by page, measured:
// 0.13-0.15 s for the pancreas CT's 840 MB display volume), which a UI thread must not wait for; a
// reference that is not the last costs nothing either way. The thread drains what is queued at exit.
void releaseInBackground(std::shared_ptr<const void> p);

} // namespace lao
