// The stored form of received texts (storage/received_codec.h): byte-exact round trips, the
// preset dictionary's worth, and damage that is always found, never read as other text.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "storage/received_codec.h"
#include "storage/sqlite_error.h"  // CorruptRow
#include "tests/full_precision_pair.h"

namespace handeye::storage {
namespace {

constexpr std::string_view kMatrixPair = handeye::test_data::kFullPrecisionPair;

std::string Encoded(std::string_view text) {
  StoreResult<std::string> stored = EncodeReceived(text, "test");
  EXPECT_TRUE(stored.ok()) << stored.status().ToString();
  return stored.ok() ? std::move(stored).value() : std::string();
}

std::string Decoded(const std::string& stored) {
  return DecodeReceived(stored.data(), stored.size(), "pairs.received");
}

std::vector<std::string> Texts() {
  std::string long_text = R"({"note": ")";  // past deflate's 32 KiB window
  for (int i = 0; i < 20000; ++i) long_text += std::to_string(i * 7919 % 10007) + " ";
  long_text += R"("})";
  std::string digits;  // runs of 1 to 600 digits, leading zeros kept: the pieces of digit_runs.h
  for (const int n : {1, 2, 3, 4, 254, 255, 256, 600}) {
    digits += (digits.empty() ? R"({"d":[")" : R"(",")") + std::string(n > 3 ? 2 : 0, '0') +
              std::string(static_cast<std::size_t>(n > 3 ? n - 2 : n), '7');
  }
  digits += R"("]})";
  return {std::string(kMatrixPair),
          digits,
          "{}",
          " \t{ \"id\" : \"caf\xc3\xa9 \\u00e9\\n\\\"\",\n\"t\": -1.5e-300 }\r\n",
          R"({"robot":{"format":"ur","values":[0.512,-0.133,0.402,2.21,-2.19,0.03]}})",
          long_text};
}

TEST(ReceivedCodec, EveryTextReadsBackByteForByte) {
  for (const std::string& text : Texts()) {
    SCOPED_TRACE(text.substr(0, 60));
    EXPECT_EQ(Decoded(Encoded(text)), text);
  }
}

// What the dictionary and the packed digits are for: the keys and the number shapes of the intake
// cost next to nothing; the digits take 3.33 bits each.
TEST(ReceivedCodec, AFullPrecisionPairTakesUnderHalfItsText) {
  EXPECT_LE(Encoded(kMatrixPair).size(), 245u) << "of " << kMatrixPair.size();
  const std::string ur =
      R"({"robot":{"format":"ur","values":[0.512,-0.133,0.402,2.21,-2.19,0.03]}})";
  EXPECT_LE(Encoded(ur).size(), 50u) << "of " << ur.size();
}

// Deflate cannot shorten "{}": the text is kept as it is, behind the same header.
TEST(ReceivedCodec, ATextDeflateCannotShortenIsStoredAsItIs) {
  const std::string stored = Encoded("{}");
  EXPECT_EQ(stored.size(), 5u + 2u);
  EXPECT_EQ(stored[0], '\0');
  EXPECT_EQ(stored.substr(5), "{}");
}

TEST(ReceivedCodec, ATextThatIsNotAJsonObjectIsInvalid) {
  for (const char* text : {"", "[1, 2]", "\"a\"", R"({"robot": )", "{} {}", "{\"a\": 1,}"}) {
    SCOPED_TRACE(text);
    const Status status = EncodeReceived(text, "pair 3 of the batch").status();
    EXPECT_TRUE(status.IsInvalid()) << status.ToString();
    EXPECT_NE(status.message().find("pair 3 of the batch"), std::string::npos) << status.message();
  }
}

// Decoding either fails with CorruptRow naming the column or gives exactly the text (a change in
// the padding bits after deflate's last block changes nothing): never other text.
void ExpectCorruptOrExact(const std::string& stored, const std::string& text) {
  try {
    EXPECT_EQ(Decoded(stored), text);
  } catch (const CorruptRow& e) {
    EXPECT_NE(std::string(e.what()).find("pairs.received"), std::string::npos) << e.what();
  }
}

TEST(ReceivedCodec, EveryFlippedBitIsFoundOrHarmless) {
  for (const std::string& text : {std::string(kMatrixPair), std::string("{}")}) {
    const std::string stored = Encoded(text);
    for (std::size_t i = 0; i < stored.size(); ++i) {
      for (int bit = 0; bit < 8; ++bit) {
        std::string damaged = stored;
        damaged[i] = static_cast<char>(damaged[i] ^ (1 << bit));
        SCOPED_TRACE("byte " + std::to_string(i) + " bit " + std::to_string(bit));
        ExpectCorruptOrExact(damaged, text);
      }
    }
  }
}

TEST(ReceivedCodec, TruncatedOrExtendedValuesAreCorrupt) {
  const std::string stored = Encoded(kMatrixPair);
  for (std::size_t size = 0; size < stored.size(); ++size) {
    SCOPED_TRACE(size);
    EXPECT_THROW(Decoded(stored.substr(0, size)), CorruptRow);
  }
  EXPECT_THROW(Decoded(stored + '\0'), CorruptRow);
  EXPECT_THROW(Decoded(stored + "garbage"), CorruptRow);
}

TEST(ReceivedCodec, AnUnknownFormIsCorrupt) {
  std::string stored = Encoded(kMatrixPair);
  stored[0] = 7;
  try {
    Decoded(stored);
    ADD_FAILURE() << "decoded a value of form 7";
  } catch (const CorruptRow& e) {
    EXPECT_NE(std::string(e.what()).find("unknown form 7"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace handeye::storage
