# afford_add_idl(<target> FILES <idl>... [DEPENDS <idl-target>...])
#
# Compiles IDL files at build time into a static library <target>:
#  - fastddsgen writes the data types and their Fast DDS type support (X.h/.cxx, XPubSubTypes.h/.cxx);
#  - scripts/idl_introspect.py writes X_traits.hpp/.cpp: afford::MessageTraits<T> (how core/ creates
#    the DDS type support without its users including Fast DDS), JSON conversion for `afford topic echo`,
#    and afford::register_<target>(TypeRegistry&) to register every struct of the target.
# IDL files live below ${PROJECT_SOURCE_DIR}/idl and include each other by their path from there
# (e.g. #include "afford/msg/common.idl"); users include the generated headers the same way
# (#include <afford/msg/common.h>, <afford/msg/common_traits.hpp>). Nothing generated is committed.
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(AFFORD_IDL_ROOT ${PROJECT_SOURCE_DIR}/idl CACHE INTERNAL "")
set(AFFORD_IDL_INTROSPECT ${PROJECT_SOURCE_DIR}/scripts/idl_introspect.py CACHE INTERNAL "")

function(afford_add_idl target)
  cmake_parse_arguments(ARG "" "" "FILES;DEPENDS" ${ARGN})
  if(NOT ARG_FILES)
    message(FATAL_ERROR "afford_add_idl(${target}): no FILES given")
  endif()
  set(gen_root ${CMAKE_BINARY_DIR}/idl_gen)
  # fastddsgen also writes the types of every included IDL file next to the including one, so one
  # target owns one folder of IDL and compiles it in one fastddsgen call (includes stay inside it).
  set(fastddsgen_outs)
  set(trait_outs)
  set(all_idl)
  set(target_dir "")
  foreach(idl IN LISTS ARG_FILES)
    get_filename_component(idl_abs ${idl} ABSOLUTE)
    file(RELATIVE_PATH rel ${AFFORD_IDL_ROOT} ${idl_abs})
    if(rel MATCHES "^\\.\\.")
      message(FATAL_ERROR "afford_add_idl(${target}): ${idl} is not below ${AFFORD_IDL_ROOT}")
    endif()
    get_filename_component(rel_dir ${rel} DIRECTORY)
    if(target_dir STREQUAL "")
      set(target_dir ${rel_dir})
    elseif(NOT target_dir STREQUAL rel_dir)
      message(FATAL_ERROR "afford_add_idl(${target}): all FILES must be in one folder "
                          "(${target_dir} and ${rel_dir})")
    endif()
    get_filename_component(name ${rel} NAME_WE)
    set(out_dir ${gen_root}/${rel_dir})
    list(APPEND fastddsgen_outs ${out_dir}/${name}.h ${out_dir}/${name}.cxx
                                ${out_dir}/${name}PubSubTypes.h ${out_dir}/${name}PubSubTypes.cxx)
    set(outs ${out_dir}/${name}_traits.hpp ${out_dir}/${name}_traits.cpp)
    add_custom_command(
      OUTPUT ${outs}
      COMMAND ${Python3_EXECUTABLE} ${AFFORD_IDL_INTROSPECT} traits --root ${AFFORD_IDL_ROOT}
              --out ${gen_root} ${idl_abs}
      DEPENDS ${idl_abs} ${AFFORD_IDL_INTROSPECT}
      COMMENT "idl_introspect ${rel}"
      VERBATIM)
    list(APPEND trait_outs ${outs})
    list(APPEND all_idl ${idl_abs})
  endforeach()
  set(out_dir ${gen_root}/${target_dir})
  # -cs: IDL identifiers are case-insensitive by default, which forbids the usual `Header header`.
  # Cyclone's idlc accepts the same files.
  add_custom_command(
    OUTPUT ${fastddsgen_outs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
    # Its log is kept quiet unless it fails: then it names the IDL file and line at fault.
    COMMAND sh -c "r=\"$1\"; o=\"$2\"; shift 2; \"$0\" -cs -replace -I \"$r\" -d \"$o\" \"$@\" > \"$o/fastddsgen.log\" 2>&1 || { cat \"$o/fastddsgen.log\"; exit 1; }"
            ${FASTDDSGEN_EXECUTABLE} ${AFFORD_IDL_ROOT} ${out_dir} ${all_idl}
    DEPENDS ${all_idl}
    COMMENT "fastddsgen ${target_dir}"
    VERBATIM)
  set(sources ${fastddsgen_outs} ${trait_outs})
  set(reg_cpp ${gen_root}/register_${target}.cpp)
  add_custom_command(
    OUTPUT ${reg_cpp}
    COMMAND ${Python3_EXECUTABLE} ${AFFORD_IDL_INTROSPECT} registry --root ${AFFORD_IDL_ROOT}
            --out ${gen_root} --target ${target} ${all_idl}
    DEPENDS ${all_idl} ${AFFORD_IDL_INTROSPECT}
    COMMENT "idl_introspect registry ${target}"
    VERBATIM)
  list(APPEND sources ${reg_cpp})

  add_library(${target} STATIC ${sources})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${target} PUBLIC ${gen_root})
  target_link_libraries(${target} PUBLIC fastcdr afford_type_support ${ARG_DEPENDS}
                                     PRIVATE fastrtps nlohmann_json::nlohmann_json)
  set_property(TARGET ${target} PROPERTY AFFORD_IDL_FILES ${all_idl})
endfunction()
