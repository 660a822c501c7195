# ctest: `coart align` and `coart animate` over many recordings in one run: a folder with one bad
# file (the others still finish, exit 1, no output for it), transcripts found by stem, a list file
# with a transcript column, the same phones from one job and from two, and the folder options.
#   cmake -DCOART=<tool> -DDATA=<test/data> -DOUT=<dir> -P check_align_batch.cmake
set(beat "${DATA}/beat2-scott-2/2_scott_0_2_2_cut")
set(mocha "${DATA}/mocha-fsew0-001/fsew0_001")
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}/in" "${OUT}/text")
file(COPY ${beat}.wav ${mocha}.wav DESTINATION ${OUT}/in)
file(COPY ${beat}.TextGrid DESTINATION ${OUT}/text)               # its words tier
file(WRITE ${OUT}/text/fsew0_001.txt "This was easy for us.\n")
file(WRITE ${OUT}/in/broken.wav "not a recording\n")               # fails: not audio
file(WRITE ${OUT}/text/broken.txt "whatever\n")

# a folder: two aligned, the bad one reported, exit 1, no output for it
execute_process(COMMAND ${COART} align ${OUT}/in --transcripts ${OUT}/text -o ${OUT}/a/ --jobs 2 --json
                OUTPUT_VARIABLE s ERROR_VARIABLE err RESULT_VARIABLE rc)
string(JSON files GET "${s}" files)
string(JSON failed GET "${s}" failed)
string(JSON first GET "${s}" per_file 0 speech)
string(JSON error GET "${s}" per_file 1 error)
if(NOT rc EQUAL 1 OR NOT files EQUAL 3 OR NOT failed EQUAL 1 OR NOT first MATCHES "2_scott_0_2_2_cut.wav$"
   OR NOT error MATCHES "broken.wav" OR NOT err MATCHES "coart: .*broken.wav")
  message(FATAL_ERROR "batch with a bad file: rc ${rc}, ${files} files, ${failed} failed, '${error}': ${err}")
endif()
foreach(f 2_scott_0_2_2_cut fsew0_001)
  if(NOT EXISTS ${OUT}/a/${f}.TextGrid)
    message(FATAL_ERROR "batch: ${f}.TextGrid not written")
  endif()
endforeach()
file(GLOB left ${OUT}/a/broken* ${OUT}/a/.coart-*)
if(left)
  message(FATAL_ERROR "batch: output left for the bad file: ${left}")
endif()
# the batch's phones are those of a single run
execute_process(COMMAND ${COART} align ${beat}.wav --transcript ${beat}.TextGrid -o ${OUT}/single.TextGrid
                OUTPUT_QUIET RESULT_VARIABLE rc)
file(READ ${OUT}/single.TextGrid one)
file(READ ${OUT}/a/2_scott_0_2_2_cut.TextGrid two)
if(rc OR NOT one STREQUAL two)
  message(FATAL_ERROR "batch and single alignments differ")
endif()

# a list file (relative paths, a transcript column, a comment), one job, .json outputs, compared
# with the references in a folder: the MFA words of the BEAT2 cut
file(WRITE ${OUT}/list.tsv "# recordings\nin/fsew0_001.wav\ttext/fsew0_001.txt\nin/2_scott_0_2_2_cut.wav\ttext/2_scott_0_2_2_cut.TextGrid\n")
file(MAKE_DIRECTORY ${OUT}/ref)
file(COPY ${beat}.TextGrid DESTINATION ${OUT}/ref)
file(COPY ${mocha}.lab DESTINATION ${OUT}/ref)
execute_process(COMMAND ${COART} align --list ${OUT}/list.tsv -o ${OUT}/b --ext .json --jobs 1
                        --compare ${OUT}/ref --json
                OUTPUT_VARIABLE s ERROR_VARIABLE err RESULT_VARIABLE rc)
string(JSON failed GET "${s}" failed)
string(JSON w50 GET "${s}" compare within_50ms)
if(rc OR NOT failed EQUAL 0 OR w50 LESS 0.9 OR NOT EXISTS ${OUT}/b/fsew0_001.json)
  message(FATAL_ERROR "batch from a list: rc ${rc}, ${failed} failed, within 50 ms ${w50}: ${err}")
endif()
file(READ ${OUT}/b/fsew0_001.json j)
string(JSON w2 GET "${j}" words 2 label)
if(NOT w2 STREQUAL "easy")
  message(FATAL_ERROR "batch .json: third word '${w2}'")
endif()
execute_process(COMMAND ${COART} align --list ${OUT}/list.tsv -o ${OUT}/c/ --compare ${OUT}/ref
                        --compare-words --json --jobs 1
                OUTPUT_VARIABLE s RESULT_VARIABLE rc)
# one decoder aligned MOCHA first, then the cut: the same phones as the cut alone
file(READ ${OUT}/c/2_scott_0_2_2_cut.TextGrid after_other)
if(NOT one STREQUAL after_other)
  message(FATAL_ERROR "the cut aligned differently after another recording")
endif()
string(JSON rw GET "${s}" per_file 1 compare reference_words)
string(JSON w50 GET "${s}" per_file 1 compare within_50ms)
if(rc OR NOT rw EQUAL 41 OR w50 LESS 0.9)
  message(FATAL_ERROR "batch --compare-words: rc ${rc}, ${rw} reference words, within 50 ms ${w50}")
endif()

# animate over the list: an animation and the phones each
execute_process(COMMAND ${COART} animate --list ${OUT}/list.tsv -o ${OUT}/anim --ext .csv --phones ${OUT}/anim-phones
                OUTPUT_QUIET ERROR_VARIABLE err RESULT_VARIABLE rc)
if(rc OR NOT EXISTS ${OUT}/anim/fsew0_001.csv OR NOT EXISTS ${OUT}/anim-phones/2_scott_0_2_2_cut.TextGrid)
  message(FATAL_ERROR "animate over a list: rc ${rc}: ${err}")
endif()

# the outputs would overwrite the transcripts beside the recordings: refused, nothing touched
file(MAKE_DIRECTORY ${OUT}/same)
file(COPY ${beat}.wav ${beat}.TextGrid DESTINATION ${OUT}/same)
file(READ ${OUT}/same/2_scott_0_2_2_cut.TextGrid before)
execute_process(COMMAND ${COART} align ${OUT}/same -o ${OUT}/same
                OUTPUT_QUIET ERROR_VARIABLE err RESULT_VARIABLE rc)
file(READ ${OUT}/same/2_scott_0_2_2_cut.TextGrid after)
if(NOT rc EQUAL 1 OR NOT err MATCHES "refusing to overwrite" OR NOT before STREQUAL after)
  message(FATAL_ERROR "batch output onto its transcript: rc ${rc}, stderr '${err}'")
endif()

# refused before any work: -o a file, --text with several, two recordings of one stem
file(MAKE_DIRECTORY ${OUT}/other)
file(COPY ${mocha}.wav DESTINATION ${OUT}/other)
foreach(bad "${OUT}/in/fsew0_001.wav|${OUT}/single.TextGrid|a file"
            "${OUT}/in/fsew0_001.wav|${OUT}/d.TextGrid|a folder .FOLDER/., not a file"
            "${OUT}/in/fsew0_001.wav;--text;hello|${OUT}/d|not --text"
            "${OUT}/in/fsew0_001.wav;${OUT}/other/fsew0_001.wav|${OUT}/d|the same output")
  string(REPLACE "|" ";;" f "${bad}")
  string(REGEX MATCH "^[^|]*" args "${bad}")
  string(REGEX REPLACE "^[^|]*\\|([^|]*)\\|.*$" "\\1" o "${bad}")
  string(REGEX REPLACE "^.*\\|" "" expect "${bad}")
  execute_process(COMMAND ${COART} align ${args} ${OUT}/in/broken.wav -o ${o}
                  OUTPUT_QUIET ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(NOT rc EQUAL 1 OR NOT err MATCHES "^coart: .*${expect}" OR EXISTS ${OUT}/d OR EXISTS ${OUT}/d.TextGrid)
    message(FATAL_ERROR "refused batch '${bad}': rc ${rc}, stderr '${err}'")
  endif()
endforeach()
