# The figures of fuzzy-controlled hopping (docs/CONTROL.md), printed as Markdown.
add_executable(kurmet-hop-figures hop_figures.cpp)
target_link_libraries(kurmet-hop-figures PRIVATE kurmet_control kurmet_warnings)
