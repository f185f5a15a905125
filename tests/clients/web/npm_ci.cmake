# cmake -DNPM=... -DDIR=... -P npm_ci.cmake: `npm ci` in DIR from its package-lock.json, unless
# DIR/node_modules is already newer than the lockfile. No browser download (the tests use
# Debian's chromium).
set(stamp ${DIR}/node_modules/.sextant-npm-ci)
if(EXISTS ${stamp} AND NOT ${DIR}/package-lock.json IS_NEWER_THAN ${stamp})
  return()
endif()
set(ENV{PUPPETEER_SKIP_DOWNLOAD} 1)
set(ENV{PUPPETEER_SKIP_CHROMIUM_DOWNLOAD} 1)
execute_process(COMMAND ${NPM} ci --no-audit --no-fund --loglevel=error
  WORKING_DIRECTORY ${DIR} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "npm ci in ${DIR} failed (${rc})")
endif()
file(TOUCH ${stamp})
