# expect: fails=lesson_schedule mistake=count_not_reset
# Counts episodes since the start of training, not since the lesson began.
def lesson_schedule(measures, thresholds, min_lesson_length):
    lesson, smoothed, lessons = 0, 0.0, []
    for i, m in enumerate(measures):
        smoothed = 0.25 * smoothed + 0.75 * m
        if (
            lesson < len(thresholds)
            and i + 1 >= min_lesson_length
            and smoothed > thresholds[lesson]
        ):
            lesson += 1
        lessons.append(lesson)
    return np.array(lessons)
