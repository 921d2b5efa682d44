# Production-like deployment: teamstudy on PostgreSQL. `docker compose up` then open
# http://localhost:8000/. The app migrates the database at start.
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
  app:
    image: python:3.11-slim
    working_dir: /app
    volumes:
      - ./:/app
    environment:
      DATABASE_URL: postgresql+psycopg://teamstudy:teamstudy@db:5432/teamstudy
      HOST: 0.0.0.0
      PORT: "8000"
    command: sh -c "pip install --quiet -e '.[postgres]' && teamstudy serve"
    ports:
      - "8000:8000"
    depends_on:
      db:
        condition: service_healthy
volumes:
  pgdata:
