// XXH3 (64 bits): the checksum of the database's datasets and of the build
// journal's blocks. Fast enough (tens of GB/s) to check a whole database at
// open; detects damage, not tampering.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace handpose {

uint64_t Xxh3(const void* data, size_t bytes);

// The checksum of data given in pieces, equal to Xxh3 of their concatenation.
class Xxh3Stream {
 public:
  Xxh3Stream();
  ~Xxh3Stream();
  Xxh3Stream(Xxh3Stream&&) noexcept;
  Xxh3Stream& operator=(Xxh3Stream&&) noexcept;
  void Update(const void* data, size_t bytes);
  uint64_t Digest() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// "xxh3_64:<16 hex digits>", as stored in files.
std::string ChecksumString(uint64_t checksum);

}  // namespace handpose
