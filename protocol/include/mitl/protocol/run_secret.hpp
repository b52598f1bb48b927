#pragma once
/// \file run_secret.hpp
/// The run's secret: 128 random bits that the world and the agents of one run share and nobody
/// else knows (how they use it: mitl/protocol/run_proof.hpp). Header-only and free of DDS, so
/// that `mitl launch` can draw one in a build without the transport.
///
/// Text form: exactly 32 lowercase hexadecimal digits, as `openssl rand -hex 16` prints them;
/// this is what $MITL_RUN_ID and --run-id take. Nothing here prints a secret anywhere but into
/// the string hex() returns: error messages name where a secret came from, never its value.
#include <sys/random.h>

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace mitl::protocol {

/// The system's entropy source failed (getrandom(2) refused). No run may start then: a secret
/// drawn from anything weaker could be guessed.
class EntropyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A run's secret, 16 bytes.
class RunSecret {
 public:
  static constexpr std::size_t kBytes = 16;
  static constexpr std::size_t kHexDigits = 2 * kBytes;
  using Bytes = std::array<std::uint8_t, kBytes>;

  /// The secret made of `bytes` (tests, and parse()). Any value, all zero included.
  explicit constexpr RunSecret(const Bytes& bytes) noexcept : bytes_(bytes) {}

  /// The secret `text` spells: exactly kHexDigits characters 0-9 a-f. nullopt for anything
  /// else: another length, upper case, a sign, spaces, and all zero (which nobody drew at
  /// random: it is a placeholder, and a placeholder is guessable).
  [[nodiscard]] static std::optional<RunSecret> parse(std::string_view text) noexcept {
    if (text.size() != kHexDigits) return std::nullopt;
    Bytes bytes{};
    bool any = false;
    for (std::size_t i = 0; i < kBytes; ++i) {
      const int high = digit(text[2 * i]), low = digit(text[2 * i + 1]);
      if (high < 0 || low < 0) return std::nullopt;
      bytes[i] = static_cast<std::uint8_t>(high << 4 | low);
      any = any || bytes[i] != 0;
    }
    if (!any) return std::nullopt;
    return RunSecret(bytes);
  }

  /// What parse() accepts, for error messages (never the rejected text itself).
  static constexpr std::string_view kFormat = "32 lowercase hexadecimal digits (128 bits, e.g. `openssl rand -hex 16`)";

  /// The text form parse() reads back: kHexDigits lowercase hexadecimal digits.
  [[nodiscard]] std::string hex() const {
    static constexpr char kDigits[] = "0123456789abcdef";
    std::string text(kHexDigits, '0');
    for (std::size_t i = 0; i < kBytes; ++i) {
      text[2 * i] = kDigits[bytes_[i] >> 4];
      text[2 * i + 1] = kDigits[bytes_[i] & 0xf];
    }
    return text;
  }

  /// A fresh secret from the kernel's CSPRNG (getrandom(2), which blocks until the pool is
  /// seeded rather than hand out predictable bytes). Throws EntropyError when the kernel
  /// refuses; there is deliberately no fallback (std::random_device may be a PRNG, pid and time
  /// are guessable). Never returns the all-zero secret parse() rejects.
  [[nodiscard]] static RunSecret generate() {
    for (;;) {
      Bytes bytes{};
      std::size_t filled = 0;
      while (filled < kBytes) {
        const ssize_t got = ::getrandom(bytes.data() + filled, kBytes - filled, 0);
        if (got < 0) {
          if (errno == EINTR) continue;
          throw EntropyError(std::string("cannot draw the run's secret: getrandom: ") + std::strerror(errno));
        }
        filled += static_cast<std::size_t>(got);
      }
      for (std::uint8_t b : bytes)
        if (b != 0) return RunSecret(bytes);
      // All zero (probability 2^-128): draw again rather than return what parse() refuses.
    }
  }

  /// The 16 bytes (the HMAC key, mitl/protocol/run_proof.hpp).
  [[nodiscard]] const Bytes& bytes() const noexcept { return bytes_; }

  /// Not constant time: for bookkeeping and tests. A peer is never checked by comparing
  /// secrets (it never sends one), only by its proof, which is compared in constant time.
  friend bool operator==(const RunSecret&, const RunSecret&) = default;

 private:
  static constexpr int digit(char c) noexcept {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
  }

  Bytes bytes_;
};

/// What a process was told about the run's secret (read_run_secret()).
struct RunSecretInput {
  /// The secret; nullopt when none was given or the one given is malformed.
  std::optional<RunSecret> secret;
  /// Empty, or why the given secret is unusable, naming the flag or variable it came from
  /// (never its value, which may be a real secret with a typo in it).
  std::string error;
};

/// The secret of a process: `flag_value` (the value of `flag`, nullopt when the flag was not
/// given) wins over the environment variable $MITL_RUN_ID, which is the preferred channel (a
/// command line is readable by every local user). An empty $MITL_RUN_ID counts as unset.
[[nodiscard]] inline RunSecretInput read_run_secret(const std::optional<std::string>& flag_value,
                                                    std::string_view flag = "--run-id") {
  std::string_view text;
  std::string origin;
  if (flag_value) {
    text = *flag_value;
    origin = std::string(flag);
  } else if (const char* env = std::getenv("MITL_RUN_ID"); env && *env) {
    text = env;
    origin = "$MITL_RUN_ID";
  } else {
    return {};
  }
  if (auto secret = RunSecret::parse(text)) return {secret, {}};
  return {std::nullopt, origin + ": malformed run secret; expected " + std::string(RunSecret::kFormat)};
}

}  // namespace mitl::protocol
