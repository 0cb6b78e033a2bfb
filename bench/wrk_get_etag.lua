-- GET the URL given to wrk with If-None-Match: $BENCH_ETAG (the daemon answers 304 while the
-- session is unchanged; the bare server ignores the header and answers its fixed 200 body).
wrk.method = "GET"
wrk.headers["If-None-Match"] = os.getenv("BENCH_ETAG") or "\"1\""
dofile(os.getenv("BENCH_DIR") .. "/wrk_report.lua")
