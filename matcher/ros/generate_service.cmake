# Generates the C++ header and the Python module of one .srv with Debian's
# gencpp and genpy, the C++ one on RosAllocator (src/ros_allocator.h) instead of
# std::allocator, which C++20 left without `rebind`.
#   cmake -DSRV=... -DPYTHON=... -DCPP_OUT=... -DPY_OUT=... -P generate_service.cmake
get_filename_component(name ${SRV} NAME_WE)
set(includes -I std_msgs:/usr/share/std_msgs/msg)
execute_process(COMMAND ${PYTHON} /usr/lib/gencpp/gen_cpp.py ${SRV} -p handpose_ros -o ${CPP_OUT}
                        -e /usr/share/gencpp ${includes} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gencpp failed on ${SRV}")
endif()
foreach(header ${name}.h ${name}Request.h ${name}Response.h)
  file(READ ${CPP_OUT}/${header} text)
  string(REPLACE "std::allocator<void>" "::handpose::ros_node::RosAllocator<void>" text "${text}")
  file(WRITE ${CPP_OUT}/${header} "#include \"ros_allocator.h\"\n${text}")
endforeach()
execute_process(COMMAND ${PYTHON} /usr/lib/genpy/gensrv_py.py ${SRV} -p handpose_ros -o ${PY_OUT}/srv
                        ${includes} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "genpy failed on ${SRV}")
endif()
file(WRITE ${PY_OUT}/__init__.py "")
file(WRITE ${PY_OUT}/srv/__init__.py "from ._${name} import *\n")
