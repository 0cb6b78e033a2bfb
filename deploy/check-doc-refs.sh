#!/usr/bin/env bash
# Fails when a source file cites a Markdown document that is not in the repository, or a section
# (`docs/conventions.md "Section"`) that the document does not have. Prints each broken citation
# as file:line: reference. Optional argument: the repository root (default: this script's parent).
set -euo pipefail
cd "${1:-$(dirname "$0")/..}"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cc' '*.h' '*.js' '*.sh' '*.cmake' '*CMakeLists.txt' '*.yaml')
  mapfile -t docs < <(git ls-files '*.md')
else
  mapfile -t files < <(find . -path ./build\* -prune -o -type f \( -name '*.cc' -o -name '*.h' \
    -o -name '*.js' -o -name '*.sh' -o -name '*.cmake' -o -name CMakeLists.txt -o -name '*.yaml' \) \
    -print | sed 's|^\./||')
  mapfile -t docs < <(find . -path ./build\* -prune -o -type f -name '*.md' -print | sed 's|^\./||')
fi
exists() {  # a repository path, or a bare name that some document of the repository has
  local ref=${1#/} doc
  [ -f "$ref" ] && return 0
  for doc in "${docs[@]}"; do [ "$(basename "$doc")" = "$(basename "$ref")" ] && return 0; done
  return 1
}
others=()
for f in "${files[@]}"; do [ "$f" = deploy/check-doc-refs.sh ] || others+=("$f"); done  # examples
broken=0 cited=0
while IFS=: read -r f line ref; do
  cited=$((cited + 1))
  exists "$ref" || { echo "$f:$line: $ref is not in the repository" >&2; broken=$((broken + 1)); }
done < <(grep -HnoE '[A-Za-z0-9_./-]*[A-Za-z0-9_-]\.md\b' "${others[@]}" || true)
# A cited section must be a heading of the document.
while IFS=: read -r f line ref; do
  doc=${ref%% *} section=${ref#*\"} section=${section%\"}
  grep -qxF "## $section" "$doc" 2>/dev/null ||
    { echo "$f:$line: $doc has no section \"$section\"" >&2; broken=$((broken + 1)); }
done < <(grep -HnoE 'docs/[a-z_]+\.md "[^"]+"' "${others[@]}" || true)
if [ "$broken" -gt 0 ]; then
  echo "$broken broken document citations" >&2
  exit 1
fi
echo "document citations: $cited in ${#files[@]} files, all present"
