# navint_idl_library(<target> IDL <files...>)
# Runs fastddsgen at build time on the IDL files and builds the generated sources into one library.
# Nothing generated is committed; the outputs live in the build tree.
find_program(FASTDDSGEN fastddsgen REQUIRED)

function(navint_idl_library target)
  cmake_parse_arguments(ARG "" "" "IDL" ${ARGN})
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/navint/msg)
  file(MAKE_DIRECTORY ${out_dir})
  set(sources "")
  set(idl_paths "")
  foreach(idl IN LISTS ARG_IDL)
    get_filename_component(name ${idl} NAME_WE)
    list(APPEND idl_paths ${CMAKE_CURRENT_SOURCE_DIR}/${idl})
    list(APPEND sources ${out_dir}/${name}.cxx ${out_dir}/${name}PubSubTypes.cxx)
    list(APPEND headers ${out_dir}/${name}.h ${out_dir}/${name}PubSubTypes.h)
  endforeach()
  add_custom_command(
    OUTPUT ${sources} ${headers}
    COMMAND ${FASTDDSGEN} -replace -d ${out_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${idl_paths}
            > ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen.log
    DEPENDS ${idl_paths}
    COMMENT "fastddsgen: generating DDS types from ${ARG_IDL}"
    VERBATIM)
  add_library(${target} STATIC ${sources})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${target} SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated
                                                     ${CMAKE_CURRENT_BINARY_DIR}/generated/navint/msg)
  target_link_libraries(${target} PUBLIC fastrtps fastcdr)
  target_compile_options(${target} PRIVATE -w)
endfunction()
