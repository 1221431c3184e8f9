# flydar-rate-estimator: spin rate and heading from the saturated gyro and the magnetometer.
add_subdirectory(core)
foreach(part node bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
