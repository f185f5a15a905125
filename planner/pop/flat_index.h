#ifndef SEXTANT_PLANNER_POP_FLAT_INDEX_H_
#define SEXTANT_PLANNER_POP_FLAT_INDEX_H_

// Flat (offset + data) lists, the layout of the relaxed explorations (relaxed_plan.h,
// timed_reach.h): on a task of hundreds of thousands of snaps, one array per list would cost
// an allocation and a cache miss each.

#include <cstdint>
#include <vector>

namespace sextant::planner::pop {

// Item i lists data[off[i]] .. data[off[i + 1] - 1], each a key in [0, num_keys). Sets, for
// each key k, inv[inv_off[k]] .. inv[inv_off[k + 1] - 1] to the items that list it, in
// increasing item order (a counting sort).
inline void InvertFlatIndex(const std::vector<int32_t>& off, const std::vector<int32_t>& data,
                            int32_t num_keys, std::vector<int32_t>* inv_off,
                            std::vector<int32_t>* inv) {
  inv_off->assign(num_keys + 1, 0);
  for (int32_t k : data) ++(*inv_off)[k + 1];
  for (int32_t k = 0; k < num_keys; ++k) (*inv_off)[k + 1] += (*inv_off)[k];
  inv->resize(data.size());
  std::vector<int32_t> fill(inv_off->begin(), inv_off->end() - 1);
  const int32_t items = static_cast<int32_t>(off.size()) - 1;
  for (int32_t i = 0; i < items; ++i) {
    for (int32_t j = off[i]; j < off[i + 1]; ++j) (*inv)[fill[data[j]]++] = i;
  }
}

}  // namespace sextant::planner::pop

#endif  // SEXTANT_PLANNER_POP_FLAT_INDEX_H_
