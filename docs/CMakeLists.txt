# The reference documentation, one target: `cmake --build build --target docs` writes
#   build/docs/cpp/html/  the C++ API from lib/include/wip's comments (Doxygen: reference/
#                         Doxyfile.in, the `//` comments made Doxygen's by doxygen_filter.py)
#   build/docs/html/      the Python API from the built module's docstrings (Sphinx autodoc), the
#                         tutorial notebook executed, and the README's sections as pages
# Warnings are errors in both (WARN_AS_ERROR, sphinx-build -W). WIP_DOCS: AUTO (the default) builds
# the target where Doxygen, Sphinx, nbconvert and the Python module are found, ON requires them,
# OFF leaves it out. The test docs.reference_covers_api builds it and checks that every public
# function of lib/include/wip and every public name of the module is in it (label docs: the
# Release pass of scripts/test.sh only, as the sanitizer build has no module); it runs after the
# notebook's test and takes the notebook it executed.
set(WIP_DOCS AUTO CACHE STRING "Build the reference documentation (target docs): AUTO, ON or OFF")
set_property(CACHE WIP_DOCS PROPERTY STRINGS AUTO ON OFF)
if(WIP_DOCS STREQUAL "OFF")
  return()
endif()

find_package(Doxygen)
find_program(WIP_SPHINX_BUILD sphinx-build)
# The interpreter the module was built for (python/CMakeLists.txt), which autodoc imports it into.
set(WIP_DOCS_PYTHON "")
if(TARGET _wip)
  get_directory_property(WIP_DOCS_PYTHON DIRECTORY ${PROJECT_SOURCE_DIR}/python
                         DEFINITION Python_EXECUTABLE)
endif()
set(WIP_DOCS_MISSING "")
if(NOT DOXYGEN_FOUND)
  list(APPEND WIP_DOCS_MISSING "doxygen")
endif()
if(NOT WIP_SPHINX_BUILD)
  list(APPEND WIP_DOCS_MISSING "sphinx-build (python3-sphinx)")
endif()
if(NOT TARGET _wip OR NOT WIP_DOCS_PYTHON)
  list(APPEND WIP_DOCS_MISSING "the Python module (WIP_PYTHON)")
else()
  execute_process(COMMAND ${WIP_DOCS_PYTHON} -c "import sphinx, nbconvert, ipykernel, matplotlib"
                  RESULT_VARIABLE WIP_DOCS_NO_MODULES OUTPUT_QUIET ERROR_QUIET)
  if(WIP_DOCS_NO_MODULES)
    list(APPEND WIP_DOCS_MISSING
         "sphinx, nbconvert, ipykernel or matplotlib for ${WIP_DOCS_PYTHON}")
  endif()
endif()
if(WIP_DOCS_MISSING)
  list(JOIN WIP_DOCS_MISSING ", " WIP_DOCS_MISSING)
  if(WIP_DOCS STREQUAL "ON")
    message(FATAL_ERROR "WIP_DOCS is ON but not found: ${WIP_DOCS_MISSING} (Debian: doxygen "
                        "python3-sphinx python3-nbconvert python3-ipykernel)")
  endif()
  message(STATUS "wip: no docs target (not found: ${WIP_DOCS_MISSING})")
  return()
endif()
message(STATUS "wip: docs target (Doxygen ${DOXYGEN_VERSION}, ${WIP_SPHINX_BUILD})")

set(WIP_DOCS_OUT ${CMAKE_CURRENT_BINARY_DIR})
set(Python_EXECUTABLE_FOR_DOCS ${WIP_DOCS_PYTHON})
configure_file(reference/Doxyfile.in ${WIP_DOCS_OUT}/Doxyfile @ONLY)
file(GLOB WIP_DOCS_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/include/wip/*.h)
set(WIP_DOCS_ENV ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python MPLBACKEND=Agg
    PYDEVD_DISABLE_FILE_VALIDATION=1)
# The module as built (its Python files, python/CMakeLists.txt's list, and the extension):
# autodoc and the notebook read it.
get_directory_property(WIP_DOCS_PY_FILES DIRECTORY ${PROJECT_SOURCE_DIR}/python
                       DEFINITION WIP_PY_FILES)
set(WIP_DOCS_MODULE _wip wip_python_files ${WIP_DOCS_PY_FILES})

add_custom_command(OUTPUT ${WIP_DOCS_OUT}/cpp/xml/index.xml
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${WIP_DOCS_OUT}/cpp
  COMMAND ${DOXYGEN_EXECUTABLE} ${WIP_DOCS_OUT}/Doxyfile
  DEPENDS ${WIP_DOCS_HEADERS} ${WIP_DOCS_OUT}/Doxyfile reference/doxygen_filter.py
  COMMENT "Doxygen: the C++ API into ${WIP_DOCS_OUT}/cpp/html" VERBATIM)
set(WIP_DOCS_NOTEBOOK_RUN ${PROJECT_BINARY_DIR}/python/notebook/tutorial.ipynb)
add_custom_command(OUTPUT ${WIP_DOCS_OUT}/tutorial.ipynb
  COMMAND ${WIP_DOCS_ENV} ${WIP_DOCS_PYTHON}
          ${CMAKE_CURRENT_SOURCE_DIR}/reference/execute_notebook.py
          ${PROJECT_SOURCE_DIR}/examples/tutorial.ipynb ${WIP_DOCS_OUT}/tutorial.ipynb
          ${WIP_DOCS_NOTEBOOK_RUN} $<TARGET_FILE:_wip> ${WIP_DOCS_PY_FILES}
  DEPENDS ${PROJECT_SOURCE_DIR}/examples/tutorial.ipynb ${WIP_DOCS_MODULE}
          reference/execute_notebook.py
  COMMENT "examples/tutorial.ipynb executed for the docs" VERBATIM)
add_custom_command(OUTPUT ${WIP_DOCS_OUT}/html/objects.inv
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${WIP_DOCS_OUT}/sphinx ${WIP_DOCS_OUT}/html
  COMMAND ${WIP_DOCS_ENV} ${WIP_DOCS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/reference/make_pages.py
          ${PROJECT_SOURCE_DIR} ${WIP_DOCS_OUT}/sphinx ${WIP_DOCS_OUT}/tutorial.ipynb
  COMMAND ${WIP_DOCS_ENV} ${WIP_SPHINX_BUILD} -W --keep-going -q -b html
          -c ${CMAKE_CURRENT_SOURCE_DIR}/reference/sphinx
          ${WIP_DOCS_OUT}/sphinx ${WIP_DOCS_OUT}/html
  DEPENDS ${WIP_DOCS_OUT}/tutorial.ipynb ${PROJECT_SOURCE_DIR}/README.md ${WIP_DOCS_MODULE}
          reference/make_pages.py reference/sphinx/conf.py
  COMMENT "Sphinx: the Python API, the tutorial and the README into ${WIP_DOCS_OUT}/html" VERBATIM)
add_custom_target(docs DEPENDS ${WIP_DOCS_OUT}/cpp/xml/index.xml ${WIP_DOCS_OUT}/html/objects.inv)

if(WIP_BUILD_TESTS)
  add_test(NAME docs.reference_covers_api
           COMMAND bash -c "\"$0\" --build \"$1\" --target docs && \"$2\" \"$3\" \"$4\" \"$5\""
                   ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR} ${WIP_DOCS_PYTHON}
                   ${CMAKE_CURRENT_SOURCE_DIR}/reference/check_docs.py ${PROJECT_SOURCE_DIR}
                   ${WIP_DOCS_OUT})
  set_tests_properties(docs.reference_covers_api PROPERTIES LABELS docs TIMEOUT 600
                       RESOURCE_LOCK wip_build_tree
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
  # After the notebook's test, whose executed copy the docs then take (execute_notebook.py).
  set_tests_properties(docs.reference_covers_api PROPERTIES FIXTURES_REQUIRED wip_tutorial)
endif()
