#include "handpose/core/checksum.h"

#include <xxhash.h>

#include <fmt/format.h>

namespace handpose {

uint64_t Xxh3(const void* data, size_t bytes) { return XXH3_64bits(data, bytes); }

struct Xxh3Stream::State {
  XXH3_state_t* s = XXH3_createState();
  ~State() { XXH3_freeState(s); }
};

Xxh3Stream::Xxh3Stream() : state_(std::make_unique<State>()) { XXH3_64bits_reset(state_->s); }
Xxh3Stream::~Xxh3Stream() = default;
Xxh3Stream::Xxh3Stream(Xxh3Stream&&) noexcept = default;
Xxh3Stream& Xxh3Stream::operator=(Xxh3Stream&&) noexcept = default;

void Xxh3Stream::Update(const void* data, size_t bytes) {
  if (bytes > 0) XXH3_64bits_update(state_->s, data, bytes);
}

uint64_t Xxh3Stream::Digest() const { return XXH3_64bits_digest(state_->s); }

std::string ChecksumString(uint64_t checksum) { return fmt::format("xxh3_64:{:016x}", checksum); }

}  // namespace handpose
