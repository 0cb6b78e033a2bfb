-- POST application/json bodies read from $BENCH_BODIES (one body per line), in turn; each wrk
-- thread starts at a different line. The bodies carry no client id, so none is a duplicate.
local bodies = {}
for line in io.lines(os.getenv("BENCH_BODIES")) do
  if #line > 0 then bodies[#bodies + 1] = line end
end
local requests_ = {}
local next_ = 0
local threads_ = 0

function setup(thread)
  thread:set("offset", threads_ * 37)
  threads_ = threads_ + 1
end

function init(args)
  wrk.headers["Content-Type"] = "application/json"
  for k, body in ipairs(bodies) do requests_[k] = wrk.format("POST", nil, nil, body) end
  next_ = (offset or 0) % #requests_
end

function request()
  next_ = next_ % #requests_ + 1
  return requests_[next_]
end

dofile(os.getenv("BENCH_DIR") .. "/wrk_report.lua")
