// SPDX-License-Identifier: Apache-2.0
// The two query kinds every variant answers. They are template arguments, so the hot
// loop has no runtime switch (as in madmann91/bvh's IsAnyHit).
#pragma once

namespace kdtrav {

enum class Query { closest_hit, any_hit };

}  // namespace kdtrav
