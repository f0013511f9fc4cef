#pragma once
/// @file
/// The last answers of a pure function of an immutable object, kept per thread: for a force law
/// asked the same arguments several times an evaluation (its force, its power, another
/// element's power), where the answer is dear (a power of the gas law, a wind profile's power
/// law and a gust's sine). Per thread, since one object serves every run of its system and runs
/// go side by side; keyed by the object's identity, unique in the process, so an object made
/// where another was freed is never mistaken for it.

#include <array>
#include <cstddef>
#include <cstdint>

namespace prsls {

/// A new identity, never given before in this process (thread-safe).
std::uint64_t newIdentity();

/// Up to `Slots` answers of type Value by (identity, two arguments), the oldest replaced first.
/// Arguments compare exactly (a NaN never matches: it is computed again).
template <typename Value, std::size_t Slots>
class KeptResults {
public:
  template <typename Compute>
  Value get(std::uint64_t identity, double first, double second, Compute compute) {
    for (const Entry& entry : entries_)
      if (entry.identity == identity && entry.first == first && entry.second == second) return entry.value;
    Entry& entry = entries_[next_];
    next_ = (next_ + 1) % Slots;
    entry = Entry{identity, first, second, compute()};
    return entry.value;
  }

private:
  struct Entry {
    std::uint64_t identity = 0;  ///< 0: empty (identities start at 1)
    double first = 0, second = 0;
    Value value{};
  };
  std::array<Entry, Slots> entries_{};
  std::size_t next_ = 0;
};

}  // namespace prsls
