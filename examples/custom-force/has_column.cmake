# cmake -DHISTORY=history.csv -DCOLUMN=name -P has_column.cmake: fails unless the header has the column.
cmake_minimum_required(VERSION 3.16)
file(STRINGS "${HISTORY}" header LIMIT_COUNT 1)
string(REPLACE "," ";" columns "${header}")
if(NOT COLUMN IN_LIST columns)
  message(FATAL_ERROR "${HISTORY} has no column ${COLUMN}: ${header}")
endif()
