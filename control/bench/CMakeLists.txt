# The figures of fuzzy-controlled hopping (docs/CONTROL.md), printed as Markdown.
add_executable(kurmet-hop-figures hop_figures.cpp)
target_link_libraries(kurmet-hop-figures PRIVATE kurmet_control kurmet_warnings)

# The figures of the high jump (docs/CONTROL.md §5), printed as Markdown.
add_executable(kurmet-jump-figures jump_figures.cpp)
target_link_libraries(kurmet-jump-figures PRIVATE kurmet_control kurmet_warnings)
