// The stored form of `received` values (pairs, stream samples, verifications: the JSON object as
// the client sent it), shared by both engines. Internal to storage/.
//
// A stored value is (DO NOT CHANGE THE LAYOUT OR THE DICTIONARY: both are on disk; a new form
// takes a new tag and keeps the old one readable):
//   byte 0      the form: 1 = raw deflate (RFC 1951) with storage/received_codec.cc's preset
//               dictionary, 0 = the text as is (when deflate would not make it shorter)
//   bytes 1-4   CRC-32 (zlib's crc32) of the text, little-endian: damage is found, never read as
//               other text (raw deflate has no check of its own)
//   bytes 5...  the deflate stream, or the text
// Decoding gives the text back byte for byte.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "storage/status.h"

namespace handeye::storage {

// The stored form of `text`; kInvalid (naming `what`, e.g. "pair 3 of the batch") when the text is
// not a well-formed JSON object: the check the schema made while the column held text.
StoreResult<std::string> EncodeReceived(std::string_view text, const std::string& what);

// The text of a stored value read from `column` ("pairs.received"). A value that is not of the
// form above (damaged, truncated, an unknown tag, a CRC that does not match) throws CorruptRow
// naming the column (storage/sqlite_error.h).
std::string DecodeReceived(const void* data, std::size_t size, const char* column);

}  // namespace handeye::storage
