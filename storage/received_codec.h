// The stored form of `received` values (pairs, stream samples, verifications: the JSON object as
// the client sent it), shared by both engines. Internal to storage/.
//
// A stored value is (DO NOT CHANGE THE LAYOUT OR THE DICTIONARY: both are on disk; a new form
// takes a new tag and keeps the old one readable):
//   byte 0      the form: 1 = packed, 0 = the text as is (when packing would not make it shorter)
//   bytes 1-4   CRC-32 (zlib's crc32) of the text, little-endian: damage is found, never read as
//               other text (raw deflate has no check of its own)
//   bytes 5...  packed: the text's skeleton (storage/digit_runs.h) as raw deflate (RFC 1951) with
//               storage/received_codec.cc's preset dictionary, then the packed digits; or the text
// Decoding gives the text back byte for byte.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "storage/status.h"

namespace handeye::storage {

// The stored form of `text`; kInvalid (naming `what`, e.g. "pair 3 of the batch") when the text is
// not a well-formed JSON object: the check the schema made while the column held text.
StoreResult<std::string> EncodeReceived(std::string_view text, const std::string& what);

// The stored forms of a batch's texts (items with a `received_json`: NewPair, NewStreamSample), in
// order. Callers encode before their write transaction: writers on several threads then encode in
// parallel instead of one after another under the store's write lock. kInvalid names the first
// text that is not a JSON object as "<noun> <position> of the batch".
template <typename Item>
StoreResult<std::vector<std::string>> EncodeBatch(const std::vector<Item>& items,
                                                  const std::string& noun) {
  std::vector<std::string> stored;
  stored.reserve(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    StoreResult<std::string> one =
        EncodeReceived(items[i].received_json, noun + " " + std::to_string(i) + " of the batch");
    if (!one.ok()) return one.status();
    stored.push_back(std::move(one).value());
  }
  return stored;
}

// The text of a stored value read from `column` ("pairs.received"). A value that is not of the
// form above (damaged, truncated, an unknown tag, a CRC that does not match) throws CorruptRow
// naming the column (storage/sqlite_error.h).
std::string DecodeReceived(const void* data, std::size_t size, const char* column);

}  // namespace handeye::storage
