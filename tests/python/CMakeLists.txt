# python/ptn_torch (docs/interop.md) against the programs: a tiny model trained here predicts
# the same in PyTorch as in ptn-predict, and a checkpoint saved from PyTorch is taken by
# ptn-predict, ptn-eval and ptn-train --encoder. Needs python3-torch and python3-numpy.
# COST: seconds it took on the 2-vCPU VM (10 s), as the long tests in ../CMakeLists.txt.
add_test(NAME pytorch_interop COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interop.sh
  $<TARGET_FILE:ptn-data> $<TARGET_FILE:ptn-train> $<TARGET_FILE:ptn-predict> $<TARGET_FILE:ptn-eval>)
set_tests_properties(pytorch_interop PROPERTIES TIMEOUT 300 COST 10)
