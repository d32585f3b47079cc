// The flume scene unit tests share: water over a porous mound with a caisson on it (a solid),
// a level zone raising the sea side to 0.24 m (the particle count changes), a level gauge, mound
// markers and a named gauge; dx = 2 cm, 10 ms.
#pragma once

#include <string>

namespace seep::test {

inline const std::string kFlume = R"([scene]
name = "flume"
dimension = 2
[domain]
lo = [0.0, 0.0]
hi = [1.0, 0.4]
[discretisation]
dx = 0.02
[[fluid]]
lo = [0.0, 0.0]
hi = [1.0, 0.2]
[[porous]]
shape = "polygon"
vertices = [[0.3, 0.0], [0.7, 0.0], [0.6, 0.1], [0.4, 0.1]]
porosity = 0.45
d50 = 0.01
[[solids]]
lo = [0.44, 0.1]
hi = [0.56, 0.3]
[walls]
faces = ["x-", "x+", "y-"]
[time]
t_end = 0.01
[output]
head_datum = 0.2
[[level_zones]]
name = "sea"
lo = [0.0, 0.0]
hi = [0.2, 0.4]
level = 0.24
[[level_gauges]]
name = "mid"
x = 0.25
[markers]
spacing = 0.02
specific_gravity = 2.03
[[gauges]]
name = "G1"
position = [0.5, 0.05]
)";

} // namespace seep::test
