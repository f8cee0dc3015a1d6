#pragma once
// What the fuzz targets share: a byte reader over libFuzzer's input, and the
// check that stops a run when an invariant breaks (a finding, with the reason).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

namespace autodrone::fuzz {

/// Takes values from the front of the input; zeros once it runs out.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : at_(data), end_(data + size) {}
  template <class T>
  T take() {
    T v{};
    const std::size_t n = std::min<std::size_t>(sizeof(T), static_cast<std::size_t>(end_ - at_));
    std::memcpy(&v, at_, n);
    at_ += n;
    return v;
  }
  /// An integer in [lo, hi].
  int in(int lo, int hi) { return lo + static_cast<int>(take<std::uint16_t>() % static_cast<unsigned>(hi - lo + 1)); }
  /// A string of up to `max` bytes, length first.
  std::string text(std::size_t max) {
    const std::size_t n = std::min<std::size_t>({take<std::uint8_t>(), max, static_cast<std::size_t>(end_ - at_)});
    std::string s(reinterpret_cast<const char*>(at_), n);
    at_ += n;
    return s;
  }
  std::size_t left() const { return static_cast<std::size_t>(end_ - at_); }

 private:
  const std::uint8_t* at_;
  const std::uint8_t* end_;
};

/// Stops the run with the broken invariant named (libFuzzer saves the input).
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "FUZZ FINDING: %s\n", what.c_str());
  std::abort();
}
inline void require(bool ok, const std::string& what) {
  if (!ok) finding(what);
}

}  // namespace autodrone::fuzz
