# SPDX-License-Identifier: Apache-2.0
# ClusterFuzzLite project file (the workflow is .github/workflows/cflite_pr.yml).
language: c++
