# cmake -DINPUT_DIR=<dir> -DFILES=<a,b,...> -DOUTPUT=<file.cc> -P embed_ui.cmake
#
# Writes a C++ source with the dashboard's assets (server/ui_assets.h): one NUL-terminated array
# per file, as hex escapes like api/embed_file.cmake (no content can break the literal), and a
# table {path, content type, ETag, bytes} that FindUiAsset() searches. The ETag is the SHA-1 of
# the bytes, so a browser revalidates and gets 304 until the daemon is rebuilt with new assets.
if(NOT DEFINED INPUT_DIR OR NOT DEFINED FILES OR NOT DEFINED OUTPUT)
  message(FATAL_ERROR "usage: cmake -DINPUT_DIR=<dir> -DFILES=<a,b> -DOUTPUT=<file.cc> -P embed_ui.cmake")
endif()
string(REPLACE "," ";" files "${FILES}")
set(arrays "")
set(rows "")
set(n 0)
foreach(name IN LISTS files)
  set(path "${INPUT_DIR}/${name}")
  file(READ "${path}" hex HEX)
  file(SHA1 "${path}" sha)
  string(SUBSTRING "${sha}" 0 16 etag)
  string(LENGTH "${hex}" hex_length)
  math(EXPR size "${hex_length} / 2")
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "\\\\x\\1" bytes "${hex}")
  string(REGEX REPLACE "((\\\\x[0-9a-f][0-9a-f]){32})" "\\1\"\n    \"" bytes "${bytes}")
  get_filename_component(ext "${name}" LAST_EXT)
  if(ext STREQUAL ".html")
    set(type "text/html; charset=utf-8")
  elseif(ext STREQUAL ".css")
    set(type "text/css; charset=utf-8")
  elseif(ext STREQUAL ".js" OR ext STREQUAL ".mjs")
    set(type "text/javascript; charset=utf-8")
  elseif(ext STREQUAL ".svg")
    set(type "image/svg+xml")
  elseif(ext STREQUAL ".png")
    set(type "image/png")
  elseif(ext STREQUAL ".ico")
    set(type "image/x-icon")
  else()
    message(FATAL_ERROR "embed_ui.cmake: no content type for ${name}")
  endif()
  string(APPEND arrays "const char kAsset${n}[${size} + 1] =\n    \"${bytes}\";\n\n")
  string(APPEND rows "    {\"${name}\", \"${type}\", \"\\\"${etag}\\\"\", std::string_view(kAsset${n}, ${size})},\n")
  math(EXPR n "${n} + 1")
endforeach()
file(WRITE "${OUTPUT}.tmp"
"// Generated from ${INPUT_DIR} by server/ui/embed_ui.cmake. Do not edit.
#include \"server/ui_assets.h\"

#include <array>

namespace handeye::server {

namespace {

${arrays}const std::array<UiAsset, ${n}> kAssets = {{
${rows}}};

}  // namespace

const UiAsset* FindUiAsset(std::string_view path) {
  for (const UiAsset& asset : kAssets) {
    if (asset.path == path) return &asset;
  }
  return nullptr;
}

}  // namespace handeye::server
")
# Only touch OUTPUT when it changes, so an unrelated reconfigure does not rebuild the daemon.
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.tmp")
