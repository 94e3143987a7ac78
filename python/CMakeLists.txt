# The wip Python module: the package python/wip/ (pure Python, stubs) around the extension _wip.
# Usable from the build tree (build/python/ holds the package; PYTHONPATH=build/python) and
# installed by `cmake --install build --component python` into the interpreter's site-packages.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  # Debian's interpreter, whose dist-packages hold python3-numpy and python3-pybind11, rather than
  # whatever python3 comes first on PATH (pyenv, a virtual environment).
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 COMPONENTS Interpreter Development.Module NumPy)
if(Python_FOUND)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import pybind11; print(pybind11.get_cmake_dir())"
                  OUTPUT_VARIABLE WIP_PYBIND11_DIR OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  find_package(pybind11 2.6 CONFIG HINTS ${WIP_PYBIND11_DIR})
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "wip: Python 3 with NumPy and pybind11 not found; the Python module is not built")
  return()
endif()
message(STATUS "wip: Python module for ${Python_EXECUTABLE} (pybind11 ${pybind11_VERSION})")

# The extension, linked against the static library (built with position-independent code).
pybind11_add_module(_wip MODULE NO_EXTRAS
  src/module.cc
  src/model.cc
  src/simulate.cc
  src/phase.cc
  src/pid.cc
  src/continuation.cc
  src/identify.cc
)
# front/: the JSON documents the CLI prints (the si blocks), so that to_dict() equals
# `wip CMD --json` there too; nlohmann_json with it.
target_link_libraries(_wip PRIVATE wip::front wip::wip Python::NumPy)
# The build tree's package: build/python/wip/ holds the extension beside the Python files, so
# PYTHONPATH=build/python imports it without an install.
set(WIP_PY_PACKAGE ${CMAKE_CURRENT_BINARY_DIR}/wip)
set_target_properties(_wip PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${WIP_PY_PACKAGE})
set(WIP_PY_FILES wip/__init__.py wip/_kwargs.py wip/_summaries.py wip/_wip.pyi wip/py.typed)
set(WIP_PY_COPIES "")
foreach(f IN LISTS WIP_PY_FILES)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${CMAKE_CURRENT_BINARY_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  list(APPEND WIP_PY_COPIES ${CMAKE_CURRENT_BINARY_DIR}/${f})
endforeach()
add_custom_target(wip_python_files ALL DEPENDS ${WIP_PY_COPIES})
add_dependencies(_wip wip_python_files)

# `cmake --install build --component python`: into the interpreter's site-packages (Debian:
# /usr/local/lib/python3.11/dist-packages), relative to the install prefix where it lies under it.
execute_process(COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE WIP_PY_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
file(RELATIVE_PATH WIP_PY_SITE_REL ${CMAKE_INSTALL_PREFIX} ${WIP_PY_SITE})
if(WIP_PY_SITE_REL MATCHES "^\\.\\.")
  set(WIP_PY_SITE_REL ${WIP_PY_SITE})
endif()
set(WIP_PYTHON_INSTALL_DIR ${WIP_PY_SITE_REL} CACHE PATH
    "Where `cmake --install --component python` puts the wip package (relative: to the prefix)")
install(TARGETS _wip LIBRARY DESTINATION ${WIP_PYTHON_INSTALL_DIR}/wip COMPONENT python)
list(TRANSFORM WIP_PY_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
install(FILES ${WIP_PY_FILES} DESTINATION ${WIP_PYTHON_INSTALL_DIR}/wip COMPONENT python)

# pytest under CTest (label python), the Release pass of scripts/test.sh: the module from the build
# tree, the CLI for the comparisons, the example with the Agg backend.
if(WIP_BUILD_TESTS)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest" RESULT_VARIABLE WIP_NO_PYTEST
                  OUTPUT_QUIET ERROR_QUIET)
  if(WIP_NO_PYTEST)
    message(STATUS "wip: pytest not found for ${Python_EXECUTABLE}; the Python tests are not registered")
  else()
    set(WIP_PY_TEST_ENV "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" "MPLBACKEND=Agg"
        "WIP_EXAMPLE_OUT=${CMAKE_CURRENT_BINARY_DIR}/example_out")
    if(TARGET wip_cli)  # the comparisons with the CLI's JSON (skipped without it)
      list(APPEND WIP_PY_TEST_ENV "WIP_CLI=$<TARGET_FILE:wip_cli>")
    endif()
    foreach(t api cli_equivalence errors messages interrupt example digital)
      add_test(NAME python.${t}
               COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                       ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${t}.py
               WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
      set_tests_properties(python.${t} PROPERTIES LABELS python TIMEOUT 600
                           ENVIRONMENT "${WIP_PY_TEST_ENV}")
    endforeach()
  endif()
endif()

# The package as users install it (tests/python_package/): pip into a fresh virtual environment
# from the source tree (package_venv) and from the wheel python -m build and pip wheel build
# (package_wheel), both reusing this build tree (WIP_BUILD_DIR), so nothing is compiled twice; the
# one-line refusals where it cannot (package_refusals); and the tutorial notebook, executed (its
# copy with figures under notebook/). Label package or notebook beside python: the Release pass
# of scripts/test.sh only (`-LE` in the sanitizer pass). The build tree is locked while the two
# installs run: each one runs `cmake --build` in it.
if(WIP_BUILD_TESTS)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import venv, ensurepip, pip"
                  RESULT_VARIABLE WIP_NO_VENV OUTPUT_QUIET ERROR_QUIET)
  if(WIP_NO_VENV)
    message(STATUS "wip: venv or pip missing for ${Python_EXECUTABLE} (Debian: python3-venv "
                   "python3-pip); the package tests are not registered")
  else()
    foreach(mode venv wheel)
      add_test(NAME python.package_${mode}
               COMMAND ${Python_EXECUTABLE}
                       ${PROJECT_SOURCE_DIR}/tests/python_package/install_test.py
                       ${mode} ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                       ${CMAKE_CURRENT_BINARY_DIR}/package ${PROJECT_VERSION})
      set_tests_properties(python.package_${mode} PROPERTIES LABELS "python;package" TIMEOUT 600
                           RESOURCE_LOCK wip_build_tree)
    endforeach()
    # The one-line refusals: an interpreter without NumPy, a WIP_BUILD_DIR that is no build tree.
    add_test(NAME python.package_refusals
             COMMAND ${Python_EXECUTABLE}
                     ${PROJECT_SOURCE_DIR}/tests/python_package/refusals_test.py
                     ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/package-refusals)
    set_tests_properties(python.package_refusals PROPERTIES LABELS "python;package" TIMEOUT 300)
  endif()
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import nbconvert, ipykernel, matplotlib"
                  RESULT_VARIABLE WIP_NO_NBCONVERT OUTPUT_QUIET ERROR_QUIET)
  if(WIP_NO_NBCONVERT)
    message(STATUS "wip: nbconvert, ipykernel or matplotlib missing for ${Python_EXECUTABLE} "
                   "(Debian: python3-nbconvert python3-ipykernel); the notebook is not run")
  else()
    # A cell that raises fails nbconvert, and so the test.
    add_test(NAME python.tutorial_notebook
             COMMAND ${Python_EXECUTABLE} -m nbconvert --to notebook --execute
                     --ExecutePreprocessor.timeout=300
                     --output-dir ${CMAKE_CURRENT_BINARY_DIR}/notebook
                     --output tutorial.ipynb ${PROJECT_SOURCE_DIR}/examples/tutorial.ipynb
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/examples)
    set_tests_properties(python.tutorial_notebook PROPERTIES LABELS "python;notebook" TIMEOUT 600
                         FIXTURES_SETUP wip_tutorial
                         ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};MPLBACKEND=Agg;\
PYDEVD_DISABLE_FILE_VALIDATION=1")
  endif()
endif()
