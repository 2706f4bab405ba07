#include "isa/rt/wakeup.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>
#include <utility>

namespace isa::rt {

Wakeup::Wakeup() : fd_(eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
  if (fd_ < 0) throw std::system_error(errno, std::generic_category(), "eventfd");
}

Wakeup::~Wakeup() {
  if (fd_ >= 0) close(fd_);
}

Wakeup::Wakeup(Wakeup&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

Wakeup& Wakeup::operator=(Wakeup&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

bool Wakeup::notify() noexcept {
  const std::uint64_t one = 1;
  const ssize_t n = write(fd_, &one, sizeof one);
  return n == static_cast<ssize_t>(sizeof one) || (n < 0 && errno == EAGAIN);
}

std::uint64_t Wakeup::drain() noexcept {
  std::uint64_t count = 0;
  if (read(fd_, &count, sizeof count) != static_cast<ssize_t>(sizeof count)) return 0;
  return count;
}

std::uint64_t Wakeup::wait(std::chrono::milliseconds timeout) noexcept {
  pollfd pfd{fd_, POLLIN, 0};
  const int timeout_ms = timeout.count() < 0 ? -1 : static_cast<int>(timeout.count());
  if (poll(&pfd, 1, timeout_ms) <= 0) return 0;
  return drain();
}

}  // namespace isa::rt
