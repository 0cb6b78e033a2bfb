#include "api/json_text.h"

#include <cstdio>
#include <memory>
#include <optional>
#include <set>
#include <vector>

#include "api/pose_json.h"

namespace handeye {
namespace {

using nlohmann::json;

// Where and why nlohmann's parser stops. Its DOM parser throws exceptions that do not all carry the
// position (out_of_range 406, for 1e400, does not); its SAX interface always passes it. Run only
// after a failed parse, so a valid body is parsed once.
class ErrorLocator final : public nlohmann::json_sax<json> {
 public:
  std::size_t byte = 0;
  std::string message;  // nlohmann's, without the "[json.exception...] " tag; raw client bytes

  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return true; }
  bool key(string_t&) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }
  bool parse_error(std::size_t position, const std::string& last_token,
                   const json::exception& e) override {
    byte = position;
    if (e.id == 406) {  // the one out_of_range the parser reports: a number beyond a double
      message = "number out of range: '" + last_token + "'";
    } else {
      const std::string what = e.what();
      const std::size_t end = what.find("] ");
      message = what.rfind("[json.exception.", 0) == 0 && end != std::string::npos
                    ? what.substr(end + 2)
                    : what;
    }
    return false;
  }
};

// "invalid JSON at byte B (line L, column C): reason" from nlohmann's "parse error at line L,
// column C: reason" (the byte leads: a body is one line more often than not).
std::string SyntaxMessage(std::size_t byte, const std::string& message) {
  const std::string prefix = "parse error at ";
  const std::size_t colon = message.find(": ");
  const std::string where = "invalid JSON at byte " + std::to_string(byte);
  if (message.rfind(prefix, 0) == 0 && colon != std::string::npos) {
    return where + " (" + message.substr(prefix.size(), colon - prefix.size()) +
           "): " + message.substr(colon + 2);
  }
  if (message.rfind("parse error: ", 0) == 0) return where + ": " + message.substr(13);
  return where + ": " + message;
}

// The 1-based byte position of the bracket that first nests deeper than kMaxJsonDepth, if one
// does. A scan of brackets outside strings, far cheaper than the parse: the parser judges the
// syntax afterwards.
std::optional<std::size_t> TooDeepAt(std::string_view text) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;  // the escaped character cannot end the string
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) return i + 1;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return std::nullopt;
}

// The JSON pointer of the first key that appears twice in one object, found while the document is
// parsed (nlohmann's DOM would silently keep the last value: a client that sends "x" twice
// could not tell which one counted). A parser callback: one frame per open object or array.
class DuplicateKeyFinder {
 public:
  bool operator()(int /*depth*/, json::parse_event_t event, const json& parsed) {
    if (duplicate) return true;
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        frames_.push_back({event == json::parse_event_t::object_start, {}, "", 0});
        break;
      case json::parse_event_t::key: {
        Frame& frame = frames_.back();
        frame.key = parsed.get<std::string>();
        if (!frame.keys.insert(frame.key).second) duplicate = Path();
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames_.pop_back();
        ElementDone();
        break;
      case json::parse_event_t::value:
        ElementDone();
        break;
    }
    return true;
  }

  std::optional<std::string> duplicate;

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;        // objects: the member being read
    std::size_t index = 0;  // arrays: the element being read
  };
  void ElementDone() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
  }
  std::string Path() const {
    std::string path;
    for (const Frame& frame : frames_) {
      path = frame.object ? JsonPointerChild(path, frame.key) : JsonPointerChild(path, frame.index);
    }
    return path;
  }
  std::vector<Frame> frames_;
};

// Length of the well-formed UTF-8 sequence starting at s[i] (Unicode 15, table 3-7), 0 if the
// byte there starts none.
std::size_t Utf8SequenceLength(std::string_view s, std::size_t i) {
  auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char lead = byte(i);
  if (lead < 0x80) return 1;
  std::size_t length = 0;
  unsigned char low = 0x80, high = 0xBF;  // the range of the second byte
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) low = 0xA0;   // no overlong forms
    if (lead == 0xED) high = 0x9F;  // no surrogates
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) low = 0x90;   // no overlong forms
    if (lead == 0xF4) high = 0x8F;  // nothing above U+10FFFF
  } else {
    return 0;
  }
  if (i + length > s.size() || byte(i + 1) < low || byte(i + 1) > high) return 0;
  for (std::size_t k = 2; k < length; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return length;
}

}  // namespace

Result<json> ParseJsonText(std::string_view text) {
  if (const std::optional<std::size_t> at = TooDeepAt(text)) {
    return Error::InvalidInput("", "invalid JSON at byte " + std::to_string(*at) +
                                       ": nested deeper than " + std::to_string(kMaxJsonDepth) +
                                       " levels");
  }
  auto finder = std::make_shared<DuplicateKeyFinder>();  // the callback is copied
  json doc = json::parse(
      text.begin(), text.end(),
      [finder](int depth, json::parse_event_t event, json& parsed) {
        return (*finder)(depth, event, parsed);
      },
      /*allow_exceptions=*/false);
  if (!doc.is_discarded()) {
    if (finder->duplicate) {
      return Error::InvalidInput(EscapeInvalidUtf8(*finder->duplicate),
                                 "duplicate key: this member appears more than once in its object");
    }
    return doc;
  }
  ErrorLocator locator;
  json::sax_parse(text.begin(), text.end(), &locator);
  if (locator.message.empty()) return Error::InvalidInput("", "invalid JSON");  // not expected
  return Error::InvalidInput("", EscapeInvalidUtf8(SyntaxMessage(locator.byte, locator.message)));
}

std::string EscapeInvalidUtf8(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = Utf8SequenceLength(text, i);
    if (length == 0) {
      char escaped[5];
      std::snprintf(escaped, sizeof escaped, "\\x%02X", static_cast<unsigned char>(text[i]));
      out += escaped;
      ++i;
    } else {
      out.append(text, i, length);
      i += length;
    }
  }
  return out;
}

}  // namespace handeye
