-- Like wrk_post.lua, but each request goes to the next of several sessions: POST
-- /v1/sessions/{id}/poses for the ids in $BENCH_SESSIONS (comma-separated), bodies from
-- $BENCH_BODIES in turn (bench/postgres_bench.sh: writers spread over sessions, as robots are).
local bodies = {}
for line in io.lines(os.getenv("BENCH_BODIES")) do
  if #line > 0 then bodies[#bodies + 1] = line end
end
local sessions = {}
for id in string.gmatch(os.getenv("BENCH_SESSIONS"), "[^,]+") do sessions[#sessions + 1] = id end
local next_ = 0
local threads_ = 0

function setup(thread)
  thread:set("offset", threads_ * 37)
  threads_ = threads_ + 1
end

function init(args)
  wrk.headers["Content-Type"] = "application/json"
  next_ = offset or 0
end

function request()
  next_ = next_ + 1
  local path = "/v1/sessions/" .. sessions[next_ % #sessions + 1] .. "/poses"
  return wrk.format("POST", path, nil, bodies[next_ % #bodies + 1])
end

dofile(os.getenv("BENCH_DIR") .. "/wrk_report.lua")
