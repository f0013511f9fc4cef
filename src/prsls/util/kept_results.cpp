#include "prsls/util/detail/kept_results.hpp"

#include <atomic>

namespace prsls {

std::uint64_t newIdentity() {
  static std::atomic<std::uint64_t> next{1};
  return next.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace prsls
