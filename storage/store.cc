#include "storage/store.h"

namespace handeye::storage {

Status ForEachSession(Store& store, const std::function<bool(const Session&)>& visit) {
  std::string cursor;
  for (;;) {
    auto page = store.ListSessions(kMaxPageSize, cursor);
    if (!page) return page.status();
    for (const Session& session : page->items) {
      if (!visit(session)) return Status::Ok();
    }
    if (!page->next_cursor) return Status::Ok();
    cursor = *page->next_cursor;
  }
}

}  // namespace handeye::storage
