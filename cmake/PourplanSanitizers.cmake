# With POURPLAN_SANITIZE every target is built and linked with ASan + UBSan; UBSan findings
# abort, so a test that trips one fails.
if(POURPLAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
