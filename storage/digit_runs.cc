#include "storage/digit_runs.h"

#include <algorithm>
#include <cstdint>

namespace handeye::storage {
namespace {

constexpr std::size_t kMaxPiece = 255;

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// The bits of a piece of `n` digits: 10 a group of three, 4 or 7 for one or two left.
int GroupBits(std::size_t n) { return n == 3 ? 10 : n == 2 ? 7 : 4; }

class BitWriter {
 public:
  explicit BitWriter(std::string& out) : out_(out) {}
  void Put(std::uint32_t value, int bits) {
    held_ |= static_cast<std::uint64_t>(value) << count_;
    count_ += bits;
    while (count_ >= 8) {
      out_ += static_cast<char>(held_ & 0xff);
      held_ >>= 8;
      count_ -= 8;
    }
  }
  void Finish() {
    if (count_ > 0) out_ += static_cast<char>(held_ & 0xff);
  }

 private:
  std::string& out_;
  std::uint64_t held_ = 0;
  int count_ = 0;
};

class BitReader {
 public:
  explicit BitReader(std::string_view in) : in_(in) {}
  // False when the input ends first.
  bool Get(int bits, std::uint32_t& value) {
    while (count_ < bits) {
      if (next_ == in_.size()) return false;
      held_ |= static_cast<std::uint64_t>(static_cast<unsigned char>(in_[next_++])) << count_;
      count_ += 8;
    }
    value = static_cast<std::uint32_t>(held_ & ((1u << bits) - 1));
    held_ >>= bits;
    count_ -= bits;
    return true;
  }
  // Every byte read, and the padding zero.
  bool AtCleanEnd() const { return next_ == in_.size() && count_ < 8 && held_ == 0; }

 private:
  std::string_view in_;
  std::size_t next_ = 0;
  std::uint64_t held_ = 0;
  int count_ = 0;
};

// The digits of one group (1 to 3 of them) written into `text`; false when the value is too big.
bool PutGroup(std::uint32_t value, std::size_t n, std::string& text) {
  const std::uint32_t limit = n == 3 ? 1000 : n == 2 ? 100 : 10;
  if (value >= limit) return false;
  char digits[3];
  for (std::size_t i = n; i-- > 0; value /= 10) digits[i] = static_cast<char>('0' + value % 10);
  text.append(digits, n);
  return true;
}

}  // namespace

std::optional<SplitText> SplitDigitRuns(std::string_view text) {
  SplitText split;
  split.skeleton.reserve(text.size());
  BitWriter digits(split.digits);
  for (std::size_t i = 0; i < text.size();) {
    if (text[i] == kDigitRun) return std::nullopt;
    if (!IsDigit(text[i])) {
      split.skeleton += text[i++];
      continue;
    }
    std::size_t n = 0;  // the piece: at most kMaxPiece digits from i
    while (i + n < text.size() && n < kMaxPiece && IsDigit(text[i + n])) ++n;
    split.skeleton += kDigitRun;
    split.skeleton += static_cast<char>(n);
    for (std::size_t k = 0; k < n; k += 3) {
      const std::size_t group = std::min<std::size_t>(3, n - k);
      std::uint32_t value = 0;
      for (std::size_t j = 0; j < group; ++j) value = 10 * value + (text[i + k + j] - '0');
      digits.Put(value, GroupBits(group));
    }
    i += n;
  }
  digits.Finish();
  return split;
}

const char* JoinDigitRuns(std::string_view skeleton, std::string_view digits, std::string& text) {
  text.clear();
  text.reserve(skeleton.size() + 3 * digits.size());
  BitReader bits(digits);
  for (std::size_t i = 0; i < skeleton.size(); ++i) {
    if (skeleton[i] != kDigitRun) {
      text += skeleton[i];
      continue;
    }
    if (++i == skeleton.size() || skeleton[i] == '\0') return "a digit run without its length";
    const auto n = static_cast<std::size_t>(static_cast<unsigned char>(skeleton[i]));
    for (std::size_t k = 0; k < n; k += 3) {
      const std::size_t group = std::min<std::size_t>(3, n - k);
      std::uint32_t value = 0;
      if (!bits.Get(GroupBits(group), value)) return "digits missing";
      if (!PutGroup(value, group, text)) return "a digit group out of range";
    }
  }
  if (!bits.AtCleanEnd()) return "digits left over";
  return nullptr;
}

}  // namespace handeye::storage
