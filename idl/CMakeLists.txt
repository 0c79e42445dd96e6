# One .idl per topic family (see ../shared/DESIGN.md, "Topics"); fastddsgen turns them into navint::msg.
navint_idl_library(navint_msg IDL
  geometry.idl
  world.idl
  visibility.idl
  intent.idl
  alerts.idl
  control.idl
  truth.idl)
add_library(navint::msg ALIAS navint_msg)

# The IDL text itself, for MCAP recordings (each channel's schema as self-contained OMG IDL, which
# Foxglove decodes): idl_sources.hpp maps each file name to its text. Regenerated when an IDL changes.
set(_idl_sources_header ${CMAKE_CURRENT_BINARY_DIR}/generated/navint/msg/idl_sources.hpp)
set(_idl_text "#pragma once\n// Generated from idl/*.idl by idl/CMakeLists.txt.\n#include <map>\n#include <string>\nnamespace navint::msg {\ninline const std::map<std::string, std::string>& idl_sources() {\n    static const std::map<std::string, std::string> sources{\n")
foreach(_idl geometry world visibility intent alerts control truth)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_idl}.idl)
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/${_idl}.idl _content)
  string(APPEND _idl_text "        {\"${_idl}.idl\", R\"navintidl(${_content})navintidl\"},\n")
endforeach()
string(APPEND _idl_text "    };\n    return sources;\n}\n}  // namespace navint::msg\n")
file(WRITE ${_idl_sources_header}.tmp "${_idl_text}")
configure_file(${_idl_sources_header}.tmp ${_idl_sources_header} COPYONLY)
