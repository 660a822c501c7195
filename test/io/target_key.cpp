#include <coart/io/target_key.hpp>

#include <doctest/doctest.h>

using coart::target_key;

TEST_CASE("target_key: the spellings rigs and tools use for one ARKit name compare equal") {
  CHECK(target_key("mouthSmileLeft") == "mouthsmileleft");
  for (const char* s : {"mouthSmile_L", "MouthSmileLeft", "mouth_smile_left", "mouth-smile-l",
                        "blendShape1.mouthSmileLeft", "Face.mouthSmile_L", "mouth smile L"})
    CHECK_MESSAGE(target_key(s) == "mouthsmileleft", s);
  CHECK(target_key("mouthSmile_R") == "mouthsmileright");
  CHECK(target_key("jawOpen") == target_key("JawOpen"));
}

TEST_CASE("target_key: a final '.L' is a side, not an object prefix; other sides are not read") {
  CHECK(target_key("eyeBlink.L") == "eyeblinkleft");
  CHECK(target_key("eyeBlink.R") == "eyeblinkright");
  // a trailing L that is part of the name (no separator before it) stays a letter
  CHECK(target_key("mouthRoll") == "mouthroll");
  CHECK(target_key("mouthRollL") == "mouthrolll");
  // a name ending in a dot keeps everything before it
  CHECK(target_key("Face.") == "face");
}

TEST_CASE("target_key: the Oculus viseme spellings ih/oh/ou read as I/O/U") {
  CHECK(target_key("viseme_ih") == target_key("viseme_I"));
  CHECK(target_key("viseme_oh") == target_key("viseme_O"));
  CHECK(target_key("viseme_ou") == target_key("viseme_U"));
  CHECK(target_key("viseme_aa") == "visemeaa");
  CHECK(target_key("viseme_aa") != target_key("viseme_E"));
}
