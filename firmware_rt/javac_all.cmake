# Compiles every .java file lcm-gen wrote (their names are not known before
# generation, so the glob has to happen at build time).
file(GLOB_RECURSE sources ${SRC}/*.java)
execute_process(COMMAND ${JAVAC} -nowarn -cp ${CLASSPATH} -d ${OUT} ${sources} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "javac failed (${rc})")
endif()
