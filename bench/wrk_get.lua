-- A plain GET of the URL given to wrk (no revalidation header): the daemon answers the whole
-- body every time, the bare server its fixed 200 body.
wrk.method = "GET"
dofile(os.getenv("BENCH_DIR") .. "/wrk_report.lua")
