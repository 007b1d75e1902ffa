"""Settings Hypothesis found that once broke a run, kept as examples for more than one test."""

import musclelab as ml

#: A sampled total length that peaks at 0.79 s: the soleus's tendon went past the force limit
#: (28,564 N; 10 F0M is 28,300) and back within one step, and the run went on as if it had
#: not (tests/test_validation.py, tests/test_inverse.py).
FORCE_LIMIT_TOUCHED = ml.Generic(
    ml.sampled_length([0.0, 0.17777777777777778, 0.37777777777777777, 0.4444444444444444,
                       0.7888888888888889, 0.7999999999999999, 0.9777777777777777,
                       1.2444444444444445, 1.5333333333333334, 1.6222222222222222,
                       1.7555555555555555, 1.911111111111111, 1.9555555555555555],
                      [0.41796875, 0.40625, 0.40625, 0.395, 0.4510225232593041,
                       0.4518929586654116, 0.4375, 0.4375, 0.4375, 0.4375, 0.4375, 0.4375,
                       0.4375]),
    ml.sampled_activation([0.203125, 0.3900408878504673, 0.40873247663551404,
                           0.7077978971962617, 1.0068633177570094, 1.3059287383177571,
                           1.455461448598131, 1.6049941588785048, 1.7545268691588787,
                           1.9040595794392525, 2.053592289719626],
                          [0.0, 0.125, 0.15625, 1.0625, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                          clip=True))
