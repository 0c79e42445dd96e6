# One folder per executable; each is a component library (linked by the launcher and the tests)
# plus a thin main.cpp.
add_subdirectory(simulator)
add_subdirectory(controller)
add_subdirectory(recognizer)
add_subdirectory(visibility)
add_subdirectory(planner)
