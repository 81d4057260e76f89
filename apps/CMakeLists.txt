# apps: the single `trc` executable. Its commands live in libraries so tests can link them.
foreach(dir cli render bench)
  add_subdirectory(${dir})
endforeach()
# apps: the remaining commands (info, export, diff, compare, sh-table) and main.
add_library(trc_app STATIC compare_command.cpp diff_command.cpp export_command.cpp info_command.cpp sh_table_command.cpp)
target_link_libraries(trc_app PUBLIC trc_app_bench PRIVATE trc_image)

add_executable(trc main.cpp)
target_link_libraries(trc PRIVATE trc_app)
