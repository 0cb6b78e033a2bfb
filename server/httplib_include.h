// cpp-httplib, without the `_res` macro of <resolv.h> that it pulls in: Eigen names parameters
// `_res`, and the macro breaks every Eigen header included after it.
#pragma once

#include <httplib.h>

#ifdef _res
#undef _res
#endif
