# MuJoCo (Debian libmujoco-dev) for the tests and the benchmark of the MuJoCo export: include once;
# defines the target mujoco::mujoco. A test and benchmark dependency only (the library writes the
# MJCF text without MuJoCo).
if(NOT TARGET mujoco::mujoco)
  find_package(mujoco REQUIRED)
  # Debian 12's package config lists include directories of MuJoCo's build dependencies (qhull) that
  # need not be installed and that its public headers do not use: keep the existing ones.
  get_target_property(mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  set(mujoco_existing_includes)
  foreach(dir IN LISTS mujoco_includes)
    if(EXISTS "${dir}")
      list(APPEND mujoco_existing_includes "${dir}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${mujoco_existing_includes}")
endif()
