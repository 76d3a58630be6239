# expect: fails=lesson_schedule mistake=one_episode_late
# Compares before counting the episode: a lesson lasts min_lesson_length + 1 episodes.
def lesson_schedule(measures, thresholds, min_lesson_length):
    lesson, smoothed, episodes, lessons = 0, 0.0, 0, []
    for m in measures:
        smoothed = 0.25 * smoothed + 0.75 * m
        if (
            lesson < len(thresholds)
            and episodes >= min_lesson_length
            and smoothed > thresholds[lesson]
        ):
            lesson, episodes = lesson + 1, 0
        else:
            episodes += 1
        lessons.append(lesson)
    return np.array(lessons)
