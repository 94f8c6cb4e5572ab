// SPDX-License-Identifier: Apache-2.0
// The whole library: build a tree (build.hpp), trace rays (trace.hpp) with any
// registered variant (registry.hpp).
#pragma once
#include "kdtrav/budget.hpp"
#include "kdtrav/build.hpp"
#include "kdtrav/contracts.hpp"
#include "kdtrav/leaf_intersector.hpp"
#include "kdtrav/mesh.hpp"
#include "kdtrav/observer.hpp"
#include "kdtrav/packet.hpp"
#include "kdtrav/stream.hpp"
#include "kdtrav/registry.hpp"
#include "kdtrav/self_check.hpp"
#include "kdtrav/trace.hpp"
#include "kdtrav/tree.hpp"
