// JSON text from clients: parsing with an error that says what is wrong and where, a bound on
// nesting, and escaping of client bytes before a message echoes them. Shared by every route that
// reads a body, the NDJSON lines and `handeye solve`.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "solver/status.h"

namespace handeye {

// The deepest nesting of arrays and objects accepted. The deepest valid document (a batch of pairs
// in matrix form) nests 5 levels; the bound keeps a body of 100,000 brackets away from the parts of
// the JSON library that recurse (copy, dump, comparison) and would overflow the stack.
inline constexpr int kMaxJsonDepth = 64;

// `text` parsed as one JSON document. Errors are InvalidInput with path "" and a message that names
// the reason and the byte position, e.g. "invalid JSON at byte 31: number out of range: '1e400'",
// "invalid JSON at byte 9 (line 1, column 9): syntax error while parsing value - invalid literal;
// last read: '\"name\":N'" or "invalid JSON at byte 65: nested deeper than 64 levels". Client bytes
// quoted in the message are passed through EscapeInvalidUtf8. A key that appears twice in one
// object is an error too, with the JSON pointer of the second one as its path (the only error
// with a non-empty path: the text is JSON, but not an unambiguous document). Never throws.
Result<nlohmann::json> ParseJsonText(std::string_view text);

// `text` with every byte that is not part of a well-formed UTF-8 sequence (RFC 3629: no overlong
// forms, no surrogates, nothing above U+10FFFF) written as the four characters "\xNN": always
// valid UTF-8, and the offending bytes stay readable. Valid text is returned unchanged.
std::string EscapeInvalidUtf8(std::string_view text);

}  // namespace handeye
