// SPDX-License-Identifier: Apache-2.0
#include "scenes.hpp"

#include "oracle/oracle.hpp"

namespace kdtrav::verify {

using testkit::closed_box;
using testkit::NamedScene;

bool strictly_inside(const std::vector<Triangle>& mesh, Vec3 p) {
    int sign = 0;
    for (const Triangle& t : mesh) {
        const int o = oracle::orientation(t.v0, t.v1, t.v2, p);
        if (o == 0) {
            if (oracle::degenerate(t)) continue;  // no plane: no constraint
            return false;
        }
        if (sign == 0) sign = o;
        if (o != sign) return false;
    }
    return sign != 0;
}

std::vector<NamedScene> edge_case_scenes() {
    const float h = 0.5f;
    std::vector<NamedScene> scenes;

    // Nested closed boxes on the half-grid sharing a corner and three faces: splits in
    // the planes 0 through the inner box's faces, flat cells on them, rays along them.
    {
        auto t = closed_box({-h, -h, -h}, {h, h, h});
        const auto inner = closed_box({-h, -h, -h}, {0, 0, 0});
        t.insert(t.end(), inner.begin(), inner.end());
        scenes.push_back({"nested-boxes", t});
    }

    // Three orthogonal squares through the origin: splits in the planes x, y, z = 0
    // with triangles lying in them.
    {
        std::vector<Triangle> t;
        for (int a = 0; a < 3; ++a) {
            const int b = (a + 1) % 3, c = (a + 2) % 3;
            Vec3 p[4];
            const float s[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
            for (int k = 0; k < 4; ++k) {
                p[k][a] = 0;
                p[k][b] = s[k][0] * h;
                p[k][c] = s[k][1] * h;
            }
            t.push_back({p[0], p[1], p[2]});
            t.push_back({p[0], p[2], p[3]});
            // A small triangle in a corner of the plane, so that the SAH splits.
            Vec3 q = p[2], r = p[2], u = p[2];
            q[a] = h;
            r[a] = h;
            r[b] = 1;
            u[a] = h;
            u[c] = 1;
            t.push_back({q, r, u});
        }
        scenes.push_back({"axis-planes", t});
    }

    // A coplanar stack: overlapping and duplicated triangles in z = 0 and z = 1/2,
    // plus a tall one crossing both planes.
    scenes.push_back({"coplanar-stack",
                      {{{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}},
                       {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}},
                       {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}},
                       {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
                       {{-1, 0, h}, {0, -1, h}, {h, h, h}},
                       {{0, 0, h}, {h, 0, h}, {0, h, h}},
                       {{0, -1, -1}, {0, 1, -1}, {0, 0, 1}}}});

    // Degenerate company: a fan around the origin (rays through a shared vertex and
    // along shared edges), collinear and point triangles, a duplicate.
    scenes.push_back({"fan-degenerate",
                      {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
                       {{0, 0, 0}, {0, 1, 0}, {-1, 0, 0}},
                       {{0, 0, 0}, {-1, 0, 0}, {0, -1, 0}},
                       {{0, 0, 0}, {0, -1, 0}, {1, 0, 0}},
                       {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}},
                       {{-1, -1, -1}, {0, 0, 0}, {1, 1, 1}},
                       {{h, h, h}, {h, h, h}, {h, h, h}},
                       {{-h, h, -h}, {h, -h, h}, {-h, h, -h}},
                       {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}}});

    // Thin slabs: two triangles one half-grid step apart, and a triangle touching the
    // scene box only at a corner, so leaves and cells are flat or nearly so.
    scenes.push_back({"slabs-and-corners",
                      {{{-1, -1, -h}, {1, -1, -h}, {-1, 1, -h}},
                       {{-1, -1, -h}, {1, 1, -h}, {1, -1, -h}},
                       {{1, 1, 0}, {h, 1, 1}, {1, h, 1}},
                       {{-1, -1, 1}, {-h, -1, 1}, {-1, -h, 1}},
                       {{0, 0, -1}, {h, 0, -1}, {0, h, -1}},
                       {{-h, -h, h}, {h, -h, h}, {0, h, -h}}}});
    return scenes;
}

}  // namespace kdtrav::verify
