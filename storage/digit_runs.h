// A text split into a skeleton and its digits, for the stored form of received texts
// (storage/received_codec.h): the numbers of a pose pair are nearly all of it, and deflate codes a
// digit in about 4.5 bits where packing takes 3.33. Internal to storage/.
//
// In the skeleton each maximal run of ASCII digits, cut into pieces of at most 255, is replaced by
// the byte kDigitRun and the piece's length (one byte, 1 to 255). The digits of the pieces, in
// order, are packed three to 10 bits (the value 0 to 999), a piece's last one or two digits to 4
// or 7 bits, least significant bit first; the last byte is padded with zero bits. DO NOT CHANGE:
// this is on disk.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace handeye::storage {

// Never in a JSON text: a control character must be escaped there.
inline constexpr char kDigitRun = '\x01';

struct SplitText {
  std::string skeleton;
  std::string digits;  // packed
};

// The skeleton and packed digits of `text`; nullopt when the text holds kDigitRun.
std::optional<SplitText> SplitDigitRuns(std::string_view text);

// The text of `skeleton` with the packed digits `digits` (all of them: exactly the bytes the
// skeleton's runs need) put back; nullptr, or what is wrong with the two (a run without its
// length, a group over 999, digits missing or left over).
const char* JoinDigitRuns(std::string_view skeleton, std::string_view digits, std::string& text);

}  // namespace handeye::storage
