# expect: fails=lesson_schedule mistake=mutates_input
# Right lessons, but the smoothed measure is written over the caller's measures.
def lesson_schedule(measures, thresholds, min_lesson_length):
    lesson, episodes, lessons = 0, 0, []
    for i in range(len(measures)):
        measures[i] = 0.25 * (measures[i - 1] if i else 0.0) + 0.75 * measures[i]
        episodes += 1
        if (
            lesson < len(thresholds)
            and episodes >= min_lesson_length
            and measures[i] > thresholds[lesson]
        ):
            lesson, episodes = lesson + 1, 0
        lessons.append(lesson)
    return np.array(lessons)
