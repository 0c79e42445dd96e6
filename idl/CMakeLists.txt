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
