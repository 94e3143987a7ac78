# The front layer between lib/ and the two programs: the JSON of every result and the "si" blocks
# (wip/front/json.h), written once for the CLI (analysis/) and the Python module (python/), which
# both link it. The only library that uses nlohmann_json; lib/ has none.
add_library(wip_front STATIC
  src/model.cc
  src/simulate.cc
  src/phase.cc
  src/pid.cc
  src/continuation.cc
  src/identify.cc
  src/report.cc
  src/documents.cc
  src/digital.cc
  src/margins.cc
)
add_library(wip::front ALIAS wip_front)
# The Python module links this static library into a shared object.
if(WIP_PYTHON)
  set_target_properties(wip_front PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
target_include_directories(wip_front PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wip_front PUBLIC wip::wip nlohmann_json::nlohmann_json)
