// The dashboard's files (server/ui/), embedded at build time by server/ui/embed_ui.cmake.
#pragma once

#include <string_view>

namespace handeye::server {

struct UiAsset {
  std::string_view path;          // the file name under server/ui/, e.g. "app.js"
  std::string_view content_type;  // e.g. "text/javascript; charset=utf-8"
  std::string_view etag;          // a strong entity tag of the bytes, quotes included
  std::string_view bytes;
};

// The asset named `path` (no directories), or nullptr.
const UiAsset* FindUiAsset(std::string_view path);

}  // namespace handeye::server
