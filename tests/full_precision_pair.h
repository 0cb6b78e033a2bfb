// A pair as the daemon keeps it (nlohmann's compact dump of what the client sent): full-precision
// matrices, 548 bytes (bench/scale_dataset's first stop), as a plant stores it. Shared by the
// storage tests and bench/storage_bench.
#pragma once

#include <string_view>

namespace handeye::test_data {

constexpr std::string_view kFullPrecisionPair =
    R"({"camera":{"matrix":[[0.46828292602852584,0.8648895430980369,0.18076830316687376,)"
    R"(0.16648953366626834],[0.8572373895986174,-0.49429511936237647,0.1442788718027794,)"
    R"(-1.0594981632050506],[0.2141381775030106,0.08739801607704227,-0.9728856190331352,)"
    R"(0.3366747802433235],[0,0,0,1]]},"robot":{"matrix":[[0.769591178006788,)"
    R"(-0.6349953082739723,0.06715934189796288,0.352478045986821],[0.1095063019244399,)"
    R"(0.027630799956580503,-0.9936019870816447,-0.020373770603637414],[0.6290769337473422,)"
    R"(0.7720216948789733,0.09080040783630698,0.49814410364061823],[0,0,0,1]]}})";

}  // namespace handeye::test_data
