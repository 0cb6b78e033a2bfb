#include "storage/received_codec.h"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <optional>

#include "storage/digit_runs.h"
#include "storage/sqlite_error.h"  // CorruptRow

namespace handeye::storage {
namespace {

// DO NOT CHANGE THESE VALUES: they are on disk.
constexpr unsigned char kFormText = 0;
constexpr unsigned char kFormPacked = 1;
constexpr std::size_t kHeaderBytes = 5;  // the form and the CRC-32

// The preset dictionary of form kFormPacked, whose skeleton (storage/digit_runs.h) deflate is
// given: what the intake's JSON repeats from one value to the next (nlohmann's compact dump: sorted
// keys, no spaces; docs/conventions.md "Pose forms"), the number shapes of full-precision matrix
// rows, the most frequent last, where deflate reaches it with the shortest distances. A
// full-precision matrix pair (548 bytes) deflates to about 305 bytes alone, 255 with this
// dictionary, 233 with its digits packed apart. DO NOT CHANGE IT: stored values are decoded with
// it.
constexpr std::string_view kDictionary =
    R"({"format":"abb","values":[{"format":"fanuc","values":[{"format":"yaskawa","values":[)"
    R"({"format":"kuka","values":["euler":{"angles":[],"sequence":"ZYX"},"angle_unit":"deg",)"
    R"("angle_unit":"rad","length_unit":"mm","length_unit":"m","quaternion":{"w":,"x":,"y":,"z":)"
    R"("quaternion_xyzw":["rotation_vector":[{"pose":{"matrix":[["t":"timestamp":e-17,e-16,e-05,)"
    R"({"format":"ur","values":[{"quaternion_wxyz":[],"translation":["id":"stop-],[-0.],[0.,-0.,0.)"
    R"({"camera":{"matrix":[[-0."robot":{"matrix":[[0.,[0,0,0,1]]},,[0.0,0.0,0.0,1.0]]},)"
    R"({"camera":{"matrix":[[0."robot":{"matrix":[[-0.,[0,0,0,1]]}},[0.0,0.0,0.0,1.0]]}})"
    R"([[0.4682829260285258,-0.8648895430980369,0.18076830316687376,-0.16648953366626834],)"
    R"([-0.857237389598617,0.4942951193623764,-0.144278871802779,1.0594981632050506],)";

// The dictionary as deflate sees it: its skeleton.
const std::string& SkeletonDictionary() {
  static const std::string skeleton = SplitDigitRuns(kDictionary).value().skeleton;
  return skeleton;
}
const Bytef* DictionaryBytes() {
  return reinterpret_cast<const Bytef*>(SkeletonDictionary().data());
}
uInt DictionarySize() { return static_cast<uInt>(SkeletonDictionary().size()); }

std::uint32_t Crc32(std::string_view text) {
  return static_cast<std::uint32_t>(
      crc32(0, reinterpret_cast<const Bytef*>(text.data()), static_cast<uInt>(text.size())));
}

void PutLittleEndian32(std::uint32_t value, char* out) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<char>((value >> (8 * i)) & 0xff);
}

std::uint32_t GetLittleEndian32(const unsigned char* in) {
  std::uint32_t value = 0;
  for (int i = 0; i < 4; ++i) value |= static_cast<std::uint32_t>(in[i]) << (8 * i);
  return value;
}

// One deflate and one inflate state per thread, reset for each value: initialising one costs more
// than compressing a pair. A reset clears the match hash table: memLevel 3 (1,024 entries, not
// 65,536) makes that cheap and compresses a pair as well as 9 does (texts and dictionary are
// short).
class Deflater {
 public:
  Deflater() {
    ok_ = deflateInit2(&stream_, Z_BEST_COMPRESSION, Z_DEFLATED, -15, /*memLevel=*/3,
                       Z_DEFAULT_STRATEGY) == Z_OK;
  }
  ~Deflater() { deflateEnd(&stream_); }
  Deflater(const Deflater&) = delete;
  Deflater& operator=(const Deflater&) = delete;

  // The raw deflate stream of `text` appended to `out`; false when zlib fails (out of memory).
  bool Deflate(std::string_view text, std::string& out) {
    if (!ok_ || deflateReset(&stream_) != Z_OK ||
        deflateSetDictionary(&stream_, DictionaryBytes(), DictionarySize()) != Z_OK) {
      return false;
    }
    const std::size_t start = out.size();
    out.resize(start + deflateBound(&stream_, text.size()));
    // zlib's API takes non-const input it does not write.
    stream_.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
    stream_.avail_in = static_cast<uInt>(text.size());
    stream_.next_out = reinterpret_cast<Bytef*>(out.data() + start);
    stream_.avail_out = static_cast<uInt>(out.size() - start);
    if (deflate(&stream_, Z_FINISH) != Z_STREAM_END) return false;
    out.resize(out.size() - stream_.avail_out);
    return true;
  }

 private:
  z_stream stream_{};
  bool ok_ = false;
};

class Inflater {
 public:
  Inflater() { ok_ = inflateInit2(&stream_, -15) == Z_OK; }
  ~Inflater() { inflateEnd(&stream_); }
  Inflater(const Inflater&) = delete;
  Inflater& operator=(const Inflater&) = delete;

  // The text of the raw deflate stream at the start of `in`, and in *used the bytes it takes;
  // nullptr as the error when it is whole.
  const char* Inflate(const unsigned char* in, std::size_t size, std::string& text,
                      std::size_t* used) {
    if (!ok_ || inflateReset(&stream_) != Z_OK ||
        inflateSetDictionary(&stream_, DictionaryBytes(), DictionarySize()) != Z_OK) {
      return "zlib cannot start inflating";
    }
    stream_.next_in = const_cast<Bytef*>(in);  // not written
    stream_.avail_in = static_cast<uInt>(size);
    text.resize(std::max<std::size_t>(256, 4 * size));
    std::size_t produced = 0;
    for (;;) {
      stream_.next_out = reinterpret_cast<Bytef*>(text.data() + produced);
      stream_.avail_out = static_cast<uInt>(text.size() - produced);
      const int rc = inflate(&stream_, Z_NO_FLUSH);
      produced = text.size() - stream_.avail_out;
      if (rc == Z_STREAM_END) break;
      if (rc != Z_OK) return "the deflate stream is damaged";
      if (stream_.avail_in == 0 && stream_.avail_out != 0) return "the deflate stream is truncated";
      text.resize(2 * text.size());
    }
    *used = size - stream_.avail_in;
    text.resize(produced);
    return nullptr;
  }

 private:
  z_stream stream_{};
  bool ok_ = false;
};

bool IsJsonObject(std::string_view text) {
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  return first != std::string_view::npos && text[first] == '{' && nlohmann::json::accept(text);
}

[[noreturn]] void ThrowCorrupt(const char* column, const std::string& why) {
  throw CorruptRow(std::string("column ") + column + ": stored value unreadable: " + why);
}

}  // namespace

StoreResult<std::string> EncodeReceived(std::string_view text, const std::string& what) {
  if (!IsJsonObject(text)) return Status::Invalid(what + ": received_json is not a JSON object");
  std::string stored(kHeaderBytes, '\0');
  stored[0] = static_cast<char>(kFormPacked);
  PutLittleEndian32(Crc32(text), stored.data() + 1);
  thread_local Deflater deflater;
  const std::optional<SplitText> split = SplitDigitRuns(text);  // always, for JSON
  const bool packed = split && deflater.Deflate(split->skeleton, stored);
  if (packed) stored += split->digits;
  if (!packed || stored.size() >= kHeaderBytes + text.size()) {
    stored.resize(kHeaderBytes);
    stored[0] = static_cast<char>(kFormText);
    stored.append(text);
  }
  return stored;
}

std::string DecodeReceived(const void* data, std::size_t size, const char* column) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  if (bytes == nullptr || size < kHeaderBytes) {
    ThrowCorrupt(column, std::to_string(size) + " bytes, shorter than its header");
  }
  std::string text;
  if (bytes[0] == kFormText) {
    text.assign(reinterpret_cast<const char*>(bytes + kHeaderBytes), size - kHeaderBytes);
  } else if (bytes[0] == kFormPacked) {
    thread_local Inflater inflater;
    std::string skeleton;
    std::size_t used = 0;
    const char* error =
        inflater.Inflate(bytes + kHeaderBytes, size - kHeaderBytes, skeleton, &used);
    if (error == nullptr) {
      const std::string_view digits(reinterpret_cast<const char*>(bytes + kHeaderBytes + used),
                                    size - kHeaderBytes - used);
      error = JoinDigitRuns(skeleton, digits, text);
    }
    if (error != nullptr) ThrowCorrupt(column, error);
  } else {
    ThrowCorrupt(column, "unknown form " + std::to_string(bytes[0]));
  }
  if (Crc32(text) != GetLittleEndian32(bytes + 1)) {
    ThrowCorrupt(column, "its CRC-32 does not match the text");
  }
  return text;
}

}  // namespace handeye::storage
