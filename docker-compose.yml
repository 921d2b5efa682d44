# Production-like deployment: PostgreSQL, a one-shot migration, and the app with several workers.
#   RESEARCHER_TOKEN=... docker compose up      then open http://localhost:8000/
services:
  db:
    image: postgres:15
    environment:
      POSTGRES_USER: teamstudy
      POSTGRES_PASSWORD: teamstudy
      POSTGRES_DB: teamstudy
    volumes:
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U teamstudy"]
      interval: 5s
      retries: 10

  migrate:
    image: python:3.11-slim
    working_dir: /app
    volumes:
      - ./:/app
      - venv:/venv
    environment:
      DATABASE_URL: postgresql+psycopg://teamstudy:teamstudy@db:5432/teamstudy
    command: sh -c "python -m venv /venv && /venv/bin/pip install --quiet -e '.[postgres]' && /venv/bin/teamstudy migrate"
    depends_on:
      db:
        condition: service_healthy

  app:
    image: python:3.11-slim
    working_dir: /app
    volumes:
      - ./:/app
      - venv:/venv
      - cache:/app/data/cache
    environment:
      DATABASE_URL: postgresql+psycopg://teamstudy:teamstudy@db:5432/teamstudy
      CACHE_DIR: /app/data/cache
      RESEARCHER_TOKEN: ${RESEARCHER_TOKEN:-}
      ALLOW_CONDITION_OVERRIDE: "false"
      PSEUDONYM_KEY: ${PSEUDONYM_KEY:-}
    command: /venv/bin/uvicorn teamstudy.main:create_app --factory --host 0.0.0.0 --port 8000 --workers 4 --proxy-headers
    ports:
      - "8000:8000"
    depends_on:
      migrate:
        condition: service_completed_successfully

volumes:
  pgdata:
  venv:
  cache:
