# expect: fails=lesson_schedule mistake=wrong_threshold
# Every lesson waits for the highest threshold (max(thresholds)).
def lesson_schedule(measures, thresholds, min_lesson_length):
    lesson, smoothed, episodes, lessons = 0, 0.0, 0, []
    for m in measures:
        smoothed = 0.25 * smoothed + 0.75 * m
        episodes += 1
        if (
            lesson < len(thresholds)
            and episodes >= min_lesson_length
            and smoothed > max(thresholds)
        ):
            lesson, episodes = lesson + 1, 0
        lessons.append(lesson)
    return np.array(lessons)
